"""Step-to-step noise of the loads of an LEV-shedding run, for several convection schemes.

The reference kinematics (h0/c 0.75, pitch amplitude 15°, ψ 90°, St 0.27 on the heave basis,
pivot c/3), four cycles; the measure is the fraction of each load's variance over cycles 2-4 above
10 times the motion frequency (:func:`ldvm_cosim.analysis.high_frequency_fraction`), in percent.

    PYTHONPATH=. python examples/lev_smoothness.py [--json out.json]
"""

from __future__ import annotations

import argparse
import json
import math

from ldvm_cosim import AeroSolver, SolverConfig
from ldvm_cosim.aero.config import Scheme
from ldvm_cosim.analysis import high_frequency_fraction
from ldvm_cosim.motion import anderson

#: (label, Scheme fields, n_nodes)
VARIANTS = (
    ("default (AB2), 70 nodes", {}, 70),
    ("default (AB2), 140 nodes", {}, 140),
    ("Euler for all vortices, 70 nodes", {"convection": "euler"}, 70),
    ("Euler LEVs, AB2 TEVs, 70 nodes", {"lev_convection": "euler"}, 70),
    ("Euler LEVs, AB2 TEVs, 140 nodes", {"lev_convection": "euler"}, 140),
)
LOADS = ("cl", "cd", "cm", "lesp")


def measure(dt: float, lesp_crit: float | None, scheme: dict, n_nodes: int, cycles: int = 4) -> dict:
    """The high-frequency fractions [%] of the loads over cycles 2…``cycles``."""
    kin = anderson(0.75, math.radians(15.0), math.radians(90.0), 0.27, reading="pitch_amplitude",
                   strouhal_basis="heave")
    motion, period = kin.motion(), 2 * math.pi / kin.omega
    solver = AeroSolver(SolverConfig(pivot=1 / 3, lesp_crit=lesp_crit, dt=dt, scheme=Scheme(**scheme),
                                     n_nodes=n_nodes, n_fourier=n_nodes // 2))
    solver.reset(motion(0.0))
    per = int(round(period / dt))
    loads = [solver.step(motion((k + 1) * dt), dt) for k in range(cycles * per)][per:]
    return {name: 100 * high_frequency_fraction([getattr(l, name) for l in loads], dt, period) for name in LOADS}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--json", help="also write the table as JSON")
    args = ap.parse_args()
    rows = []
    print("| dt | LESP_crit | scheme | " + " | ".join(LOADS) + " |")
    print("|---|---|---|" + "---|" * len(LOADS))
    for dt in (0.015, 0.0075):
        for lesp in (0.19, 0.11):
            for label, scheme, n_nodes in VARIANTS:
                r = measure(dt, lesp, scheme, n_nodes)
                rows.append({"dt": dt, "lesp_crit": lesp, "scheme": label, **r})
                print(f"| {dt} | {lesp} | {label} | " + " | ".join(f"{r[k]:.3f}" for k in LOADS) + " |", flush=True)
        r = measure(dt, None, {}, 70)
        rows.append({"dt": dt, "lesp_crit": None, "scheme": "default, no LEVs", **r})
        print(f"| {dt} | none | default, no LEVs | " + " | ".join(f"{r[k]:.3f}" for k in LOADS) + " |", flush=True)
    if args.json:
        with open(args.json, "w", encoding="utf-8") as f:
            json.dump(rows, f, indent=1)


if __name__ == "__main__":
    main()
