"""``ldvm-cosim sweep SWEEP.toml`` — run a parameter grid, resumably, into a tidy results table."""

from __future__ import annotations

import sys
from pathlib import Path

__all__ = ["register"]


def register(sub) -> None:
    """Add the ``sweep`` subcommand to ``sub``.

    Parameters
    ----------
    sub : argparse subparsers
        The ``ldvm-cosim`` subcommands.
    """
    p = sub.add_parser(
        "sweep", help="run a parameter sweep (a sweep file: base case + [sweep] grid) into a results table",
        description="Run every point of a sweep file (a case file plus a [sweep] grid; see "
                    "ldvm_cosim.sweep.spec) that is not yet in the results table. Local processes by "
                    "default (all cores, one thread each); a dask.distributed cluster with --scheduler.")
    p.add_argument("sweep", help="sweep file (TOML)")
    p.add_argument("--out", help="results table (.csv, or .parquet with pyarrow); default: "
                                 "<sweep>.results.parquet if pyarrow is installed, else .csv, here")
    p.add_argument("--workers", type=int, help="local worker processes (default: all cores); with "
                                               "--scheduler local, the LocalCluster's size")
    p.add_argument("--scheduler", help="dask scheduler address (tcp://host:8786), or 'local' for a "
                                       "LocalCluster on this machine")
    p.add_argument("--limit", type=int, help="run at most this many of the missing points")
    p.add_argument("--dry-run", action="store_true", help="list the points and what is left to run, run nothing")
    p.add_argument("--export-case", metavar="KEY",
                   help="print the case file (TOML) of the point with this key, for `ldvm-cosim run`")
    p.add_argument("--recheck", type=int, metavar="N",
                   help="run N finished points of the table again (spread over it) and report whether the "
                        "current solver reproduces them bit for bit; the table is not changed")
    p.add_argument("--json", action="store_true", help="with --recheck: print the report as JSON")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    p.set_defaults(func=_main)


def _main(args) -> int:
    """Run the missing points of the sweep (or ``--dry-run``, ``--export-case``, ``--recheck``).

    Returns
    -------
    int
        0, or 1 when a point failed (the first failures on stderr).

    Raises
    ------
    ValueError
        If ``--workers`` is < 1.
    """
    from ..sweep import default_results_path, load_sweep, run_sweep
    from ..sweep.results import ResultsWriter

    if args.workers is not None and args.workers < 1:
        raise ValueError(f"--workers = {args.workers}: must be >= 1")
    spec = load_sweep(args.sweep)
    out = Path(args.out) if args.out else default_results_path(spec.name)
    if args.export_case:
        return _export(spec, args.export_case)
    if args.recheck is not None:
        return _recheck(out, args)
    if args.dry_run:
        with ResultsWriter(out) as w:
            todo = [p for p in spec.points if p.key not in w.done_keys]
        runs = sum(p.n_runs for p in todo)
        extra = f" ({runs} runs with the replicas)" if runs != len(todo) else ""
        print(f"{spec.name}: {len(spec)} points over {', '.join(spec.swept_keys)}; "
              f"{len(spec) - len(todo)} done in {out}, {len(todo)} to run{extra}")
        for p in todo[:20]:
            print(f"  {p.key}  {p.label()}")
        if len(todo) > 20:
            print(f"  ... and {len(todo) - 20} more")
        return 0
    report = run_sweep(spec, out, workers=args.workers, scheduler=args.scheduler,
                       progress=not args.no_progress, limit=args.limit)
    print(report.summary())
    for line in _advice_lines(report.table):
        print(line)
    if report.failed:
        bad = report.table.where(status="error")
        for key, err in list(zip(bad["key"], bad["error"]))[:5]:
            print(f"  failed {key}: {err}", file=sys.stderr)
        return 1
    return 0


def _advice_lines(table) -> list[str]:
    """The advice of :mod:`ldvm_cosim.advice` for the table's points that shed LEVs, one line per rule.

    Each rule with how many of those points it applies to and its message for the first of them; the
    rule to run replicas is left out when the points have them. No lines when no point shed an LEV.
    """
    import json
    import textwrap

    from ..advice import lev_advice
    from ..sweep.build import build_case

    found: dict[str, list] = {}
    shed = 0
    for row in table.rows():
        lev_steps = row.get("lev_steps")
        if row.get("status") != "ok" or not lev_steps or lev_steps != lev_steps:  # NaN: no such column
            continue
        shed += 1
        parsed, options = build_case(json.loads(row["case"]))
        for a in lev_advice(parsed.config, True):
            if a.setting == "replicas" and options["replicas"]:
                continue
            found.setdefault(a.setting, [0, a.message])[0] += 1
    if not found:
        return []
    lines = [f"advice for the {shed} points that shed LEVs (docs/formulation.md section 12):"]
    for count, message in found.values():
        lines.append(textwrap.fill(f"[{count} of {shed}] {message}", width=100, initial_indent="  - ",
                                   subsequent_indent="    "))
    return lines


def _recheck(out: Path, args) -> int:
    """Exit status 0 when every re-run point reproduces bit for bit, 1 otherwise.

    ``ValueError`` if ``--recheck`` is < 1.
    """
    import json

    from ..sweep.recheck import recheck

    if args.recheck < 1:
        raise ValueError(f"--recheck = {args.recheck}: must be >= 1")
    report = recheck(out, args.recheck, workers=args.workers, progress=not (args.no_progress or args.json))
    print(json.dumps(report.as_dict(), indent=1, default=str) if args.json else report.summary())
    return 0 if report.all_equal else 1


def _export(spec, key: str) -> int:
    """Print the point's case file, with the sweep's time step written in as [solver] dt.

    ``ValueError`` for a key no point has.
    """
    import copy

    import tomli_w

    from ..sweep.build import build_case

    for p in spec.points:
        if p.key == key:
            parsed, _ = build_case(p.case)
            case = copy.deepcopy(p.case)
            case.pop("analysis", None)
            run = case.setdefault("run", {})
            run.pop("steps_per_cycle", None)
            run.pop("max_dt", None)
            note = ""
            if run.pop("replicas", None) is not None:
                run.pop("perturbation", None)
                note = "# replica 0 (unperturbed) of the point's replicas (ldvm_cosim.sweep.replicas)\n"
            case.setdefault("solver", {})["dt"] = parsed.config.dt
            sys.stdout.write(f"# sweep point {key}: {p.label()}\n" + note + tomli_w.dumps(case))
            return 0
    raise ValueError(f"--export-case {key!r}: no point of {spec.name} has that key")
