"""Limit cycle of the flat plate with LEV shedding: is it an attractor, and how does it depend on the
step and the master? Pivot 0.35c, LESP_crit 0.11, mu = 20, x_alpha = 0.05, r_alpha^2 = 0.25,
omega_h = omega_alpha, undamped, U* = 0.934 (1.33 x the exact flutter speed 0.70067).

    NUMBA_NUM_THREADS=1 nice -n 10 python examples/lco_flat_plate.py --out docs/flutter/data/lco_checks.json

Each variant starts from alpha(0) (default 20 deg, above the limit cycle) and runs `--duration` c/U.
The documented run from 10 deg (800 c/U, implicit master, recorded) is the case file
docs/flutter/cases/lco_flat_plate.toml, run by `ldvm-cosim flutter`; its figure can be drawn again
from the recording:

    python examples/lco_flat_plate.py --replot recordings/runs/lco_U0.934.mcap \
        --figure docs/flutter/lco/limit_cycle_U0.934.png
"""

import argparse
import json
import math
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parent))
from flutter_sections import LCO  # noqa: E402

from ldvm_cosim.flutter import flutter_exact  # noqa: E402
from ldvm_cosim.flutter.time_domain import limit_cycle  # noqa: E402
from ldvm_cosim.flutter.plots import plot_limit_cycle  # noqa: E402
from ldvm_cosim.flutter.recorded import history_from_recording  # noqa: E402
from ldvm_cosim.flutter.workflow import run_limit_cycle  # noqa: E402

VARIANTS = {
    "explicit_dt0.015": dict(master="explicit", dt=0.015),
    "implicit_dt0.015": dict(master="implicit", dt=0.015),
    "explicit_dt0.0075": dict(master="explicit", dt=0.0075),
}


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--variants", nargs="+", default=list(VARIANTS), choices=list(VARIANTS))
    ap.add_argument("--alpha0-deg", type=float, default=20.0)
    ap.add_argument("--duration", type=float, default=300.0)
    ap.add_argument("--speed", type=float, default=0.934)
    ap.add_argument("--out", type=Path)
    ap.add_argument("--replot", type=Path, help="draw the limit-cycle figure of this recording and stop")
    ap.add_argument("--figure", type=Path, default=Path("limit_cycle.png"))
    args = ap.parse_args()
    if args.replot:
        hist = history_from_recording(args.replot)
        lc = limit_cycle(hist, hist.meta["speed_index"])
        print(json.dumps(lc.as_dict()))
        plot_limit_cycle(hist, lc, args.figure, flutter_speed=flutter_exact(LCO).flutter_speed)
        return
    rows = []
    for name in args.variants:
        t0 = time.perf_counter()
        hist, lc, _ = run_limit_cycle(LCO, args.speed, lesp_crit=0.11, alpha0=math.radians(args.alpha0_deg),
                                      duration=args.duration, progress=False, **VARIANTS[name])
        row = {"variant": name, "alpha0_deg": args.alpha0_deg, "duration": args.duration, **VARIANTS[name],
               **lc.as_dict(), "levs_shed": int(hist["lev_shed"].sum()), "mean_iterations": hist.mean_iterations,
               "wall_time_s": time.perf_counter() - t0}
        rows.append(row)
        print(json.dumps(row), flush=True)
    if args.out:
        args.out.parent.mkdir(parents=True, exist_ok=True)
        args.out.write_text(json.dumps(rows, indent=1))


if __name__ == "__main__":
    main()
