"""``ldvm-cosim flutter`` — flutter speed of a typical section: linear theory or coupled LDVM simulation."""

from __future__ import annotations

import json
import math
import sys
from pathlib import Path

__all__ = ["register", "main"]

_SECTION_OPTIONS = (
    ("mu", "mass ratio m/(pi rho b^2)"),
    ("kappa", "density ratio pi rho b^2/m = 1/mu (NACA Report 685), instead of --mu"),
    ("a", "pivot (elastic axis), semichords from mid-chord: x_p/c = (1 + a)/2"),
    ("x_alpha", "centre of gravity aft of the pivot [semichords]"),
    ("r_alpha2", "r_alpha^2 = I_alpha/(m b^2)"),
    ("omega_h", "omega_h/omega_alpha"),
    ("c", "flap hinge, semichords from mid-chord: x_b/c = (1 + c)/2 (gives the section a flap)"),
    ("x_beta", "flap centre of gravity aft of the hinge [semichords]"),
    ("r_beta2", "r_beta^2 = I_beta/(m b^2)"),
    ("omega_beta", "omega_beta/omega_alpha"),
    ("zeta_h", "heave damping ratio"),
    ("zeta_alpha", "pitch damping ratio"),
    ("zeta_beta", "flap damping ratio"),
)


def register(sub) -> None:
    """Add the ``flutter`` subcommand to ``sub``.

    Section options are non-dimensional (a, c, x_alpha, x_beta in semichords; frequencies over ω_α);
    they override the case file.

    Parameters
    ----------
    sub : argparse subparsers
        The ``ldvm-cosim`` subcommands.
    """
    p = sub.add_parser(
        "flutter", help="flutter speed of a typical section (Theodorsen, Jones, or coupled LDVM simulation)",
        description="Flutter speed U* = U/(b omega_alpha) of a typical section given by a case file or by "
                    "options (a, c, x_alpha, x_beta in semichords; frequencies over omega_alpha). With "
                    "--method time-domain the LDVM aerofoil is coupled with the section and the growth rate of "
                    "a small perturbation is driven to zero; with --lesp-crit, runs above the flutter speed with "
                    "LEV shedding report their limit cycles.")
    p.add_argument("case", nargs="?", help="case file (TOML) with [section], optional [springs.*], [flutter], [solver]")
    g = p.add_argument_group("section (override the case file)")
    for name, text in _SECTION_OPTIONS:
        g.add_argument(f"--{name.replace('_', '-')}", dest=name, type=float, help=text)
    g.add_argument("--cubic", nargs=2, action="append", metavar=("DOF", "KAPPA"),
                   help="cubic stiffening of a spring: DOF (h, alpha, beta) and coefficient (repeatable)")
    g.add_argument("--freeplay", nargs=2, action="append", metavar=("DOF", "DELTA"),
                   help="freeplay half-width of a spring: DOF and width [h/b or rad] (repeatable)")
    p.add_argument("--method", choices=("exact", "jones", "time-domain"),
                   help="exact Theodorsen (default), Jones state space, or coupled LDVM simulation")
    p.add_argument("--json", action="store_true", help="print the result as JSON")
    t = p.add_argument_group("time domain")
    t.add_argument("--master", choices=("implicit", "explicit"), help="coupling master (default implicit)")
    t.add_argument("--dt", type=float, help="aerofoil step [c/U] (default: k*dt = --k-dt at the linear flutter point)")
    t.add_argument("--k-dt", dest="k_dt", type=float, help="reduced step k*dt (default 0.02)")
    t.add_argument("--periods", type=float, help="run length in linear flutter periods (default 10)")
    t.add_argument("--bracket", type=float, nargs=2, metavar=("LOW", "HIGH"), help="first U* bracket")
    t.add_argument("--rtol", type=float, help="relative width of the final bracket (default 0.002)")
    t.add_argument("--max-runs", dest="max_runs", type=int, help="most coupled runs in the search (default 10)")
    t.add_argument("--alpha0-deg", dest="alpha0_deg", type=float, help="initial pitch perturbation (default 0.57 deg)")
    t.add_argument("--merge-beyond", dest="merge_beyond", type=float, help="merge wake vortices beyond this [chords]")
    t.add_argument("--remove-beyond", dest="remove_beyond", type=float,
                   help="remove wake vortices beyond this [chords]")
    lco = p.add_argument_group("limit cycles (LEV shedding)")
    lco.add_argument("--lesp-crit", dest="lesp_crit", type=float, help="LESP_crit: run limit cycles with LEV shedding")
    lco.add_argument("--lco-speeds", dest="lco_speeds", type=float, nargs="+", metavar="U*",
                     help="speeds of the limit-cycle runs (default: --lco-factor x the flutter speed)")
    lco.add_argument("--lco-factor", dest="lco_factor", type=float, help="default 1.33")
    lco.add_argument("--lco-alpha0-deg", dest="lco_alpha0_deg", type=float, help="initial pitch (default 10 deg)")
    lco.add_argument("--lco-duration", dest="lco_duration", type=float,
                     help="run length [c/U] (default 40 pitch periods)")
    lco.add_argument("--lco-dt", dest="lco_dt", type=float, help="aerofoil step [c/U] (default 0.015)")
    lco.add_argument("--lco-master", dest="lco_master", choices=("implicit", "explicit"))
    lco.add_argument("--lco-merge-beyond", dest="lco_merge_beyond", type=float,
                     help="merge wake vortices beyond this [chords] (default 6)")
    lco.add_argument("--lco-remove-beyond", dest="lco_remove_beyond", type=float,
                     help="remove wake vortices beyond this [chords] (default 40)")
    lco.add_argument("--record", help="record the limit-cycle run(s) to this MCAP file")
    lco.add_argument("--snapshot-every", dest="snapshot_every", type=int,
                     help="wake snapshot every K steps (default 100)")
    p.add_argument("--plot", dest="plot_dir", help="write the figures to this folder")
    p.add_argument("--response-factors", dest="response_factors", type=float, nargs="+", metavar="F",
                   help="the response figure's runs, at these multiples of the flutter speed (default 0.95 1.05)")
    p.add_argument("--response-periods", dest="response_periods", type=float,
                   help="length of those runs in linear flutter periods (default twice --periods)")
    p.add_argument("--no-progress", action="store_true", help="no progress bars")
    p.set_defaults(func=_main)


def _study(args):
    """The :class:`~ldvm_cosim.flutter.study.FlutterStudy` of the case file and the options.

    Angles given in degrees (``--alpha0-deg``, ``--lco-alpha0-deg``) are converted to radians; ``--mu``
    and ``--kappa`` each replace the other in the file. ``FileNotFoundError`` / ``ValueError`` on a
    missing or invalid case file or a bad option.
    """
    from ..flutter.cases import study_from_dict

    raw = {}
    base = None
    if args.case:
        path = Path(args.case)
        if not path.is_file():
            raise FileNotFoundError(f"case file {str(path)!r}: no such file")
        if sys.version_info >= (3, 11):
            import tomllib
        else:  # pragma: no cover
            import tomli as tomllib
        try:
            raw = tomllib.loads(path.read_text())
        except tomllib.TOMLDecodeError as exc:
            raise ValueError(f"case file {str(path)!r}: not valid TOML ({exc})") from None
        base = path.parent
    section = {name: getattr(args, name) for name, _ in _SECTION_OPTIONS}
    if section.get("kappa") is not None and "mu" in raw.get("section", {}):
        raw = {**raw, "section": {k: v for k, v in raw["section"].items() if k != "mu"}}
    if section.get("mu") is not None and "kappa" in raw.get("section", {}):
        raw = {**raw, "section": {k: v for k, v in raw["section"].items() if k != "kappa"}}
    springs = {}
    for key, items in (("cubic", args.cubic), ("freeplay", args.freeplay)):
        for dof, value in items or ():
            try:
                springs[(dof, key)] = float(value)
            except ValueError:
                raise ValueError(f"--{key} {dof} {value}: the value must be a number") from None
    overrides = {k: getattr(args, k) for k in ("method", "master", "dt", "k_dt", "periods", "rtol", "max_runs",
                                               "merge_beyond", "remove_beyond", "lesp_crit", "lco_speeds",
                                               "lco_factor", "lco_duration", "lco_dt", "lco_master", "lco_merge_beyond",
                                               "lco_remove_beyond", "snapshot_every", "response_periods")}
    if args.bracket is not None:
        overrides["bracket"] = tuple(args.bracket)
    if args.response_factors is not None:
        overrides["response_factors"] = tuple(args.response_factors)
    if args.alpha0_deg is not None:
        overrides["alpha0"] = math.radians(args.alpha0_deg)
    if args.lco_alpha0_deg is not None:
        overrides["lco_alpha0"] = math.radians(args.lco_alpha0_deg)
    if args.record is not None:
        overrides["record"] = Path(args.record)
    if args.plot_dir is not None:
        overrides["plot_dir"] = Path(args.plot_dir)
    return study_from_dict(raw, base=base, section_overrides=section, spring_overrides=springs, **overrides)


def _main(args) -> int:
    """Run the study and print the report (or JSON).

    Exit code 0, or 1 when the study fails (no flutter in range, a run that blew up).
    """
    from ..flutter.report import format_report
    from ..flutter.workflow import run_study

    study = _study(args)
    log = None if args.json else (lambda m: print(m, file=sys.stderr, flush=True))
    try:
        result = run_study(study, progress=not (args.no_progress or args.json), log=log)
    except RuntimeError as exc:  # no flutter in range, a run that blew up: a clear message, no traceback
        print(f"ldvm-cosim flutter: error: {exc}", file=sys.stderr)
        return 1
    if args.json:
        print(json.dumps(_jsonable(result), indent=2))
    else:
        print(format_report(result))
    return 0


def _jsonable(x):
    """``x`` with non-finite floats as None and numpy scalars as Python numbers (recursively)."""
    if isinstance(x, dict):
        return {k: _jsonable(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [_jsonable(v) for v in x]
    if isinstance(x, float) and not math.isfinite(x):
        return None
    if hasattr(x, "item"):
        return x.item()
    return x


def main(argv: list[str] | None = None) -> int:
    """``python -m ldvm_cosim.commands.flutter ...``: this command on its own (same options).

    Parameters
    ----------
    argv : list of str, optional
        The arguments (default ``sys.argv[1:]``).

    Returns
    -------
    int
        The exit code (2 on bad input).
    """
    import argparse

    parser = argparse.ArgumentParser(prog="ldvm-cosim")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    register(sub)
    args = parser.parse_args(["flutter", *(sys.argv[1:] if argv is None else argv)])
    try:
        return int(args.func(args) or 0)
    except (ValueError, FileNotFoundError) as exc:
        print(f"ldvm-cosim flutter: error: {exc}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
