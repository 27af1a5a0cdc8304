"""Growth rate of the coupled LDVM + section at the exact (Theodorsen) flutter speed, against the
aerofoil time step, with both masters. Exact theory: sigma = 0 there; the coupled result must tend
to it as the step shrinks.

    NUMBA_NUM_THREADS=1 nice -n 10 python examples/flutter_time_step_convergence.py naca685-2dof \
        --k-dt 0.04 0.02 0.01 --out docs/flutter/convergence_naca685-2dof.json
"""

import argparse
import json
import math
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parent))
from flutter_sections import SECTIONS  # noqa: E402

from ldvm_cosim.aero.config import WakeManagement  # noqa: E402
from ldvm_cosim.coupling import CouplingDiverged  # noqa: E402
from ldvm_cosim.flutter import flutter_exact  # noqa: E402
from ldvm_cosim.flutter.time_domain import coupled_run, growth_rate  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("section", choices=sorted(SECTIONS))
    ap.add_argument("--k-dt", type=float, nargs="+", default=[0.04, 0.02, 0.01])
    ap.add_argument("--masters", nargs="+", default=["explicit", "implicit"])
    ap.add_argument("--periods", type=float, default=8.0)
    ap.add_argument("--speed-factor", type=float, default=1.0, help="run at this multiple of the exact U*_F")
    ap.add_argument("--merge-beyond", type=float, default=None, help="wake merging beyond this many chords")
    ap.add_argument("--out", type=Path)
    args = ap.parse_args()
    params = SECTIONS[args.section]
    lin = flutter_exact(params)
    u = args.speed_factor * lin.flutter_speed
    wake = WakeManagement(merge_beyond=args.merge_beyond) if args.merge_beyond else None
    rows = []
    for kdt in args.k_dt:
        dt = kdt / lin.reduced_frequency
        for master in args.masters:
            t0 = time.perf_counter()
            try:
                hist, sec = coupled_run(params, u, dt=dt, duration=args.periods * math.pi / lin.reduced_frequency,
                                        master=master, wake=wake)
            except CouplingDiverged as exc:   # the explicit master with a light flap
                row = {"k_dt": kdt, "dt": dt, "master": master, "speed_index": u, "diverged_at_step": exc.step,
                       "diverged_at_t": exc.step * dt, "error": str(exc.__cause__),
                       "wall_time_s": time.perf_counter() - t0}
                rows.append(row)
                print(json.dumps(row), flush=True)
                continue
            g = growth_rate(hist, sec.omega_alpha, sec.semichord)
            row = {"k_dt": kdt, "dt": dt, "master": master, "speed_index": u, "sigma": g.sigma,
                   "frequency_ratio": g.frequency, "log_decrement_sigma": g.log_decrement_sigma,
                   "mean_iterations": hist.mean_iterations, "steps": len(hist),
                   "wall_time_s": time.perf_counter() - t0}
            rows.append(row)
            print(json.dumps(row), flush=True)
    if args.out:
        args.out.parent.mkdir(parents=True, exist_ok=True)
        args.out.write_text(json.dumps({"section": args.section, "linear_flutter_speed": lin.flutter_speed,
                                        "linear_reduced_frequency": lin.reduced_frequency, "runs": rows}, indent=1))


if __name__ == "__main__":
    main()
