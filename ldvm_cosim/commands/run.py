"""``ldvm-cosim run CASE.toml`` — run a case file; and the shared machinery of ``demo``.

:func:`execute` runs a :class:`ldvm_cosim.case.Case` through :func:`ldvm_cosim.simulate.simulate`
(with the MCAP recorder or a live Rerun viewer when asked) and returns a summary of the run, its
loads and, for a periodic motion, its propulsion; :func:`print_summary` prints it.
"""

from __future__ import annotations

import json
import math
import sys
import textwrap
import time
from pathlib import Path

import numpy as np

from ..case import Case, load_case

__all__ = ["register", "execute", "print_summary"]


def register(sub) -> None:
    """Add the ``run`` subcommand to the command line's subparsers.

    Parameters
    ----------
    sub : argparse._SubParsersAction
        The subparsers of ``ldvm-cosim``.
    """
    p = sub.add_parser("run", help="run a case file (TOML): solver, motion, duration, outputs",
                       description="Run a case file and print a summary of the loads and the propulsion.")
    p.add_argument("case", help="case file (TOML); see ldvm_cosim.case for its sections")
    add_run_options(p)
    p.set_defaults(func=_main)


def add_run_options(p) -> None:
    """Add the options shared by ``run`` and ``demo`` (outputs, recording, live view, JSON, progress) to parser ``p``."""
    p.add_argument("--out", help="write the time histories here (.csv or .npz); overrides [run] output")
    p.add_argument("--record", help="record the run to this MCAP file; overrides [recording] path")
    p.add_argument("--snapshot-every", type=int, help="wake snapshot every K steps (recording)")
    p.add_argument("--rerun", action="store_true", help="stream the run live to a Rerun viewer")
    p.add_argument("--json", action="store_true", help="print the summary as JSON (for scripts)")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")


def _main(args) -> int:
    """``ldvm-cosim run``: load the case file and run it."""
    case = load_case(args.case)
    return run_case(case, args)


def run_case(case: Case, args) -> int:
    """Run ``case`` with the command-line overrides in ``args`` and print its summary.

    Parameters
    ----------
    case : Case
        The case.
    args : argparse.Namespace
        The options of :func:`add_run_options`.

    Returns
    -------
    int
        The exit status, 0.

    Raises
    ------
    ValueError
        If ``--snapshot-every`` is < 1.
    """
    if args.out:
        case.output = Path(args.out)
    if args.record:
        case.record_path = Path(args.record)
    if args.snapshot_every is not None:
        if args.snapshot_every < 1:
            raise ValueError(f"--snapshot-every = {args.snapshot_every}: must be >= 1")
        case.snapshot_every = args.snapshot_every
    summary = execute(case, progress=not (args.no_progress or args.json), live=args.rerun)
    if args.json:
        print(json.dumps(summary, indent=2))
    else:
        print_summary(summary)
    return 0


def execute(case: Case, progress: bool = True, live: bool = False) -> dict:
    """Run the case through ``simulate`` (wrapped by the recorder / live viewer when asked).

    The live view streams what the recorder writes: without a recording path, one is made in a
    temporary folder. The time histories are saved to ``case.output`` when it is set. For a periodic
    motion with at least two complete cycles, the propulsion is the cycle analysis
    (:func:`ldvm_cosim.analysis.cycle_analysis`) over cycles 2 to the last; a NaN (a standard error from
    fewer than 4 cycles) is written as None (null in the JSON).

    Parameters
    ----------
    case : Case
        The case.
    progress : bool, optional
        Show a progress bar.
    live : bool, optional
        Stream the run to a Rerun viewer.

    Returns
    -------
    dict
        ``case``, ``solver`` (its settings), ``steps``, ``t_end``, ``wall_time_s``, ``steps_per_s``,
        ``n_tev``, ``n_lev``, ``loads`` (mean, min, max of cl, cd, cm, ch, lesp), ``output``,
        ``recording``, ``advice`` (the rules of :mod:`ldvm_cosim.advice` that the settings meet, as
        ``{"setting", "message"}`` dicts; empty when no LEV was shed), and for a periodic motion
        ``propulsion`` and ``period``.
    """
    from ..advice import lev_advice
    from ..analysis import cycle_analysis
    from ..simulate import simulate
    from ..aero.solver import AeroSolver

    solver = AeroSolver(case.config)
    stepper = None
    if live and case.record_path is None:  # the live view streams what the recorder writes
        import tempfile

        case.record_path = Path(tempfile.mkdtemp(prefix="ldvm-cosim-")) / f"{case.name}.mcap"
    if case.record_path is not None:
        from ..recording import Recorder

        case.record_path.parent.mkdir(parents=True, exist_ok=True)
        stepper = Recorder(solver, case.record_path, snapshot_every=case.snapshot_every,
                           case_file=(f"{case.name}.toml", case.source.encode()))
        if live:
            from ..recording.live import add_live_viewer

            add_live_viewer(stepper)
    t0 = time.perf_counter()
    try:
        if case.structure is None:
            hist = simulate(None, case.motion, n_steps=case.n_steps, solver=solver, stepper=stepper,
                            progress=progress, gust=case.gust)
        else:  # a flexible foil ([structure]): the plate's modes coupled to the solver
            from ..flexible import run_flexible

            hist = run_flexible(case.config, case.motion, case.structure, case.n_steps, stepper=stepper)
    finally:
        if stepper is not None:
            stepper.close()
    wall = time.perf_counter() - t0
    if case.output is not None:
        case.output.parent.mkdir(parents=True, exist_ok=True)
        hist.save(case.output)

    cfg = case.config
    summary = {
        "case": case.name,
        "solver": {"foil": cfg.foil, "pivot": cfg.pivot, "hinge": cfg.hinge, "lesp_crit": cfg.lesp_crit,
                   "dt": cfg.dt, "n_nodes": cfg.n_nodes, "n_fourier": cfg.n_fourier, "scheme": cfg.scheme.name},
        "steps": int(len(hist)),
        "t_end": float(hist["t"][-1]),
        "wall_time_s": wall,
        "steps_per_s": len(hist) / wall if wall > 0 else math.inf,
        "n_tev": int(hist["n_tev"][-1]),
        "n_lev": int(hist["n_lev"][-1]),
        "loads": {name: {"mean": float(np.mean(hist[name])), "min": float(np.min(hist[name])),
                         "max": float(np.max(hist[name]))} for name in ("cl", "cd", "cm", "ch", "lesp")},
        "output": str(case.output) if case.output else None,
        "recording": str(case.record_path) if case.record_path else None,
        "advice": [a.as_dict() for a in lev_advice(cfg, bool(np.any(hist["lev_shed"])))],
    }
    if case.structure is not None:
        st = case.structure
        summary["structure"] = {"stiffness_S": st.stiffness, "mass_ratio_R": st.mass_ratio,
                                "frequency_ratio": st.frequency_ratio, "modes": st.n_modes, "support": st.support,
                                "damping": st.damping, "coupling": st.coupling,
                                "energy_balance": hist.meta["energy_balance"],
                                "mean_iterations": hist.meta["mean_iterations"],
                                "unconverged_steps": hist.meta["unconverged_steps"]}
    if case.period is not None:
        n_cyc = int(math.floor(hist["t"][-1] / case.period + 1e-9))
        if n_cyc >= 2:
            ca = cycle_analysis(hist, case.period, cycles=(2, n_cyc), chord=cfg.chord, u_ref=cfg.u_ref)
            # NaN (a standard error from fewer than 4 cycles) is null in the JSON
            summary["propulsion"] = {k: (_finite_or_none(v) if not isinstance(v, (list, dict)) else v)
                                     for k, v in ca.as_dict().items()}
            summary["propulsion"]["n_cycles"] = ca.n_cycles
            summary["period"] = case.period
    return summary


def _finite_or_none(v) -> float | None:
    """``v`` as a float, None if it is not finite."""
    v = float(v)
    return v if math.isfinite(v) else None


def _pm(value: float, err: float | None, digits: int) -> str:
    """``value ± err`` (or the value alone when there is no standard error)."""
    return f"{value:.{digits}f}" + ("" if err is None else f" ± {err:.{digits}f}")


def print_summary(s: dict, file=None) -> None:
    """Print the summary of :func:`execute`.

    The loads and, for a periodic motion, the cycle means with their standard errors over the cycles
    (:func:`ldvm_cosim.analysis.cycle_analysis`); for a run that shed LEVs, the advice on its settings
    (:mod:`ldvm_cosim.advice`).

    Parameters
    ----------
    s : dict
        The summary.
    file : file-like, optional
        Where to print; standard output by default.
    """
    file = sys.stdout if file is None else file
    sv = s["solver"]
    hinge = "none" if sv["hinge"] is None else f"{sv['hinge']:.3g}c"
    lesp = "off" if sv["lesp_crit"] is None else f"{sv['lesp_crit']:.3g}"
    w = file.write
    w(f"case {s['case']}: {sv['foil']} foil, pivot {sv['pivot']:.4g}c, flap hinge {hinge}, LESP_crit {lesp}, "
      f"dt {sv['dt']:.4g}, scheme {sv['scheme']}\n")
    w(f"  {s['steps']} steps to t = {s['t_end']:.4g} in {s['wall_time_s']:.2f} s ({s['steps_per_s']:.0f} steps/s); "
      f"{s['n_tev']} TEVs and {s['n_lev']} LEVs in the wake\n")
    w("           mean       min       max\n")
    for name, v in s["loads"].items():
        w(f"  {name:<5} {v['mean']:>9.4f} {v['min']:>9.4f} {v['max']:>9.4f}\n")
    p = s.get("propulsion")
    if p:
        c0, c1 = p["cycles"]
        ch = p["cycle_change"]
        ct_e, cp_e, eta_e = p.get("ct_stderr"), p.get("cp_stderr"), p.get("eta_stderr")
        w(f"  cycles {c0}-{c1}: CT = {_pm(p['ct'], ct_e, 4)}, CP = {_pm(p['cp'], cp_e, 4)} (heave "
          f"{p['cp_heave']:.4f}, pitch {p['cp_pitch']:.4f}, flap {p['cp_flap']:.4f}"
          + (f", camber modes {p['cp_modes']:.4f}" if p.get("cp_modes") else "") + "), "
          f"efficiency = {_pm(p['eta'], eta_e, 3)}\n")
        if ct_e is not None:
            w(f"  (± one standard error of the mean over cycles {c0}-{c1}, correlation between cycles "
              "included)\n")
        else:
            w(f"  (no standard error: it needs at least 4 averaged cycles, cycles {c0}-{c1} are "
              f"{c1 - c0 + 1}; run more cycles)\n")
        w(f"  change over the last cycle: CT {100 * ch['ct']:.2f} %, CP {100 * ch['cp']:.2f} %\n")
    if s.get("advice"):
        w("  advice for LEV runs (docs/formulation.md section 12):\n")
        for a in s["advice"]:
            w(textwrap.fill(a["message"], width=100, initial_indent="    - ", subsequent_indent="      ") + "\n")
    if s.get("output"):
        w(f"  time histories: {s['output']}\n")
    if s.get("recording"):
        w(f"  recording: {s['recording']}  (view: ldvm-cosim view {s['recording']})\n")
