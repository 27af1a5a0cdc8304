"""``ldvm-cosim gust SECTION.toml`` — the response of a typical section to a gust (coupled LDVM).

The case file::

    [section]        # SectionParameters, as for ``ldvm-cosim flutter`` (mu, a, x_alpha, r_alpha2, omega_h, ...)
    mu = 20.0
    a = -0.3
    x_alpha = 0.05
    r_alpha2 = 0.25
    omega_h = 0.5

    [gust]           # any gust of ldvm_cosim.atmosphere.profiles.gust_from_dict (velocities over U)
    kind = "one_minus_cosine"
    amplitude = 0.05
    length = 5.0     # gradient length H [chords]

    [run]
    speed_index = 2.0  # U* = U/(b omega_alpha)
    duration = 30.0    # [c/U]
    dt = 0.015         # [c/U]
    lesp_crit = 0.15   # optional: LEV shedding
    master = "explicit"  # optional: "explicit" (staggered) or "implicit" (iterated)

The aerofoil is non-dimensional (c = U = 1), coupled with the section from rest by the explicit
staggered master or the implicit one (``[run] master`` or ``--master``). The output: the peaks of
the gust, h/b, α (and β), C_l with their times, and the final state; ``--out`` writes the time
histories (CSV or .npz).

``--envelope 2.5,5,10,25`` runs the 1 − cos gust of the case's amplitude at each gradient length H
[chords] instead, each over 2H + ``--settle`` c/U, and prints the peak |h/b|, |α|, |C_l| of the LDVM
and of the linear reference (:mod:`ldvm_cosim.atmosphere.envelope`) with their differences;
``--plot`` draws the envelope.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover
    import tomli as tomllib

__all__ = ["register", "main", "parse_gust_case"]

_RUN_KEYS = {"speed_index", "duration", "dt", "lesp_crit", "master"}


def register(sub) -> None:
    p = sub.add_parser("gust", help="gust response of a typical section (coupled LDVM)",
                       description="Response of a typical section, coupled with the LDVM aerofoil, to a gust given by "
                                   "a case file with [section], [gust] and [run] (speed_index, duration, dt, "
                                   "lesp_crit).")
    p.add_argument("case", help="case file (TOML)")
    p.add_argument("--json", action="store_true", help="print the summary as JSON")
    p.add_argument("--out", help="write the time histories (.csv or .npz)")
    p.add_argument("--progress", action="store_true", help="show a progress bar")
    p.add_argument("--master", choices=["explicit", "implicit"], default=None,
                   help="coupling master (default: the case's [run] master, else explicit)")
    p.add_argument("--envelope", metavar="H1,H2,...", default=None,
                   help="peak-load envelope: the 1-cos gust at these gradient lengths [chords], against the linear "
                        "reference")
    p.add_argument("--settle", type=float, default=30.0,
                   help="with --envelope: the window after each gust has passed [c/U] (default 30)")
    p.add_argument("--reference", choices=["frequency", "state-space"], default="frequency",
                   help="with --envelope: the linear reference (default: frequency, exact Theodorsen and Sears)")
    p.add_argument("--plot", metavar="PNG", default=None, help="with --envelope: draw the envelope to this file")
    p.set_defaults(func=main)


def parse_gust_case(text: str, base: Path | None = None) -> dict:
    """The parameters of a gust case: {params, gust, speed_index, duration, dt, lesp_crit, master}; a
    ``ValueError`` naming the section and key for bad input."""
    from ..atmosphere.profiles import gust_from_dict
    from ..flutter.cases import section_from_dict

    try:
        raw = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise ValueError(f"gust case: not valid TOML ({exc})") from None
    unknown = sorted(set(raw) - {"section", "gust", "run"})
    if unknown:
        raise ValueError(f"gust case: unknown sections {unknown}; known: ['gust', 'run', 'section']")
    for name in ("section", "gust", "run"):
        if name not in raw:
            raise ValueError(f"gust case: a [{name}] section is required")
    run = raw["run"]
    bad = sorted(set(run) - _RUN_KEYS)
    if bad:
        raise ValueError(f"gust case [run]: unknown keys {bad}; known: {sorted(_RUN_KEYS)}")
    if "speed_index" not in run:
        raise ValueError("gust case [run]: speed_index is required")
    out = {"params": section_from_dict(raw["section"]), "gust": gust_from_dict(raw["gust"], base=base)}
    for key, default in (("speed_index", None), ("duration", 30.0), ("dt", 0.015)):
        value = run.get(key, default)
        if isinstance(value, bool) or not isinstance(value, (int, float)) or not value > 0 or value == float("inf"):
            raise ValueError(f"gust case [run]: {key} = {value!r}: expected a finite number > 0")
        out[key] = float(value)
    lesp = run.get("lesp_crit")
    if lesp is not None and (isinstance(lesp, bool) or not isinstance(lesp, (int, float)) or not lesp > 0):
        raise ValueError(f"gust case [run]: lesp_crit = {lesp!r}: expected a number > 0")
    out["lesp_crit"] = None if lesp is None else float(lesp)
    master = run.get("master", "explicit")
    if master not in ("explicit", "implicit"):
        raise ValueError(f"gust case [run]: master = {master!r}: expected 'explicit' or 'implicit'")
    out["master"] = master
    return out


def _envelope(args, case) -> int:
    """``--envelope``: the peak-load envelope against H (``ValueError`` for bad input, naming it)."""
    import numpy as np

    from ..atmosphere.envelope import envelope_table, gust_envelope, linear_envelope, parse_lengths, plot_envelope
    from ..atmosphere.profiles import OneMinusCosine

    lengths = parse_lengths(args.envelope)
    if not isinstance(case["gust"], OneMinusCosine):
        raise ValueError(f"--envelope: the case's [gust] is {type(case['gust']).__name__}; the envelope needs "
                         "kind = \"one_minus_cosine\" (its amplitude is used, its length replaced by each H)")
    if case["gust"].start != 0.0:
        raise ValueError(f"--envelope: [gust] start = {case['gust'].start!r}: the envelope's gusts start at t = 0")
    if case["lesp_crit"] is not None:
        raise ValueError("--envelope: [run] lesp_crit is set; the comparison with the linear reference needs "
                         "LEV shedding off (remove lesp_crit)")
    if case["params"].has_flap:
        raise ValueError("--envelope: the section has a flap (c given); the linear reference is the 2-DOF section")
    if not (args.settle >= 0 and args.settle != float("inf")):
        raise ValueError(f"--settle = {args.settle!r}: expected a finite number >= 0 (c/U)")
    log = (lambda line: print(line, file=sys.stderr)) if args.progress else None
    result = gust_envelope(case["params"], case["speed_index"], lengths, amplitude=case["gust"].amplitude,
                           settle=args.settle, dt=case["dt"], master=args.master or case["master"],
                           reference=args.reference, progress=args.progress, log=log)
    result["case"] = str(args.case)
    if args.plot:
        lo, hi = min(lengths), max(lengths)
        dense = np.geomspace(lo, hi, 24) if hi > lo else [lo]
        curve = linear_envelope(case["params"], case["speed_index"], dense, amplitude=case["gust"].amplitude,
                                settle=args.settle, reference=args.reference)
        result["plot"] = str(plot_envelope(result, args.plot, curve=curve))
    if args.json:
        print(json.dumps(result, indent=2))
    else:
        print(envelope_table(result))
        if args.plot:
            print(f"figure: {result['plot']}")
    return 0


def main(args) -> int:
    from ..atmosphere.response import gust_response

    path = Path(args.case)
    if not path.is_file():
        raise FileNotFoundError(f"case file {str(path)!r}: no such file")
    case = parse_gust_case(path.read_text(), base=path.parent)
    if getattr(args, "envelope", None) is not None:
        if args.out:
            raise ValueError("--out with --envelope: the envelope writes no time histories (use --json or --plot)")
        return _envelope(args, case)
    if getattr(args, "plot", None):
        raise ValueError("--plot needs --envelope (the figure is the envelope against H)")
    master = getattr(args, "master", None) or case["master"]
    summary, hist = gust_response(case["params"], case["speed_index"], case["gust"], dt=case["dt"],
                                  duration=case["duration"], lesp_crit=case["lesp_crit"], master=master,
                                  progress=args.progress)
    summary["case"] = str(path)
    if args.out:
        hist.save(args.out)
        summary["out"] = str(args.out)
    if args.json:
        print(json.dumps(summary, indent=2))
    else:
        print(f"gust response at U* = {summary['speed_index']:g} ({summary['n_steps']} steps, "
              f"t = {summary['duration']:g}, {summary['master']} master)")
        for key in ("gust_peak", "h_over_b_peak", "alpha_deg_peak", "beta_deg_peak", "cl_peak"):
            if key in summary:
                print(f"  {key[:-5]:>10}: peak {summary[key]['value']:+.5g} at t = {summary[key]['t']:.4g}")
    return 0
