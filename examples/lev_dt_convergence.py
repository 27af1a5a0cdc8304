"""Time-step convergence of ensemble-mean CT and CP in a heavy-shedding case, for two schemes.

``--case report``: the validation report's LEV case (h0/c 0.75, pitch amplitude 38.1°, ψ 75°,
St 0.355 on the heave basis); ``--case st045``: h0/c 0.75, α0 15° (first-harmonic reading), ψ 90°,
St 0.45 on the heave basis. Pivot c/3, LESP_crit 0.11, far wake managed (removed beyond 10 c,
merged beyond 3 c).
Each ensemble: ``--replicas`` runs whose pitch amplitude differs by multiples of 1e-9 rad,
``--cycles`` cycles, means over cycles ``--first`` (2) to the last; the ensemble mean ± its standard error
(the replicas' standard deviation / √n) and the replicas' spread (standard deviation of the
per-run means, relative to the ensemble mean).

    PYTHONPATH=. python examples/lev_dt_convergence.py [--replicas 4] [--cycles 7] [--dts 0.015,0.005]
        [--schemes 0,1] [--case report] [--first 2] [--json out.json]
"""

from __future__ import annotations

import argparse
import json
import math
from concurrent.futures import ProcessPoolExecutor

import numpy as np

#: (label, Scheme fields, n_nodes)
SCHEMES = (("default (AB2), 70 nodes", {}, 70), ("Euler LEVs, AB2 TEVs, 140 nodes", {"lev_convection": "euler"}, 140),
           ("default (AB2), 140 nodes", {}, 140), ("Euler LEVs, AB2 TEVs, 70 nodes", {"lev_convection": "euler"}, 70))


#: The cases: (h0/c, amplitude [deg], reading, ψ [deg], St on the heave basis).
CASES = {"report": (0.75, 38.1, "pitch_amplitude", 75.0, 0.355),  # the validation report's LEV case
         "st045": (0.75, 15.0, "max_aoa", 90.0, 0.45)}  # α0 15° (first harmonic), St 0.45


def one_run(args) -> tuple[float, float]:
    """CT and CP of one replica: (dt, scheme fields, n_nodes, replica index, cycles, case, first cycle)."""
    from ldvm_cosim import SolverConfig, WakeManagement
    from ldvm_cosim.aero.config import Scheme
    from ldvm_cosim.analysis import cycle_analysis
    from ldvm_cosim.motion import anderson
    from ldvm_cosim.simulate import simulate

    dt, scheme, n_nodes, replica, cycles, case, first = args
    h0, amp, reading, psi, st = CASES[case]
    kin = anderson(h0, math.radians(amp) + 1e-9 * replica, math.radians(psi), st, reading=reading,
                   strouhal_basis="heave")
    period = 2 * math.pi / kin.omega
    cfg = SolverConfig(pivot=1 / 3, lesp_crit=0.11, dt=dt, scheme=Scheme(**scheme), n_nodes=n_nodes,
                       n_fourier=n_nodes // 2,
                       wake=WakeManagement(remove_beyond=10.0, merge_beyond=3.0, merge_tolerance=1e-3))
    hist = simulate(cfg, kin.motion(), duration=cycles * period)
    a = cycle_analysis(hist, period, cycles=(first, cycles))
    return a.ct, a.cp


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--replicas", type=int, default=4)
    ap.add_argument("--cycles", type=int, default=7)
    ap.add_argument("--dts", default="0.015,0.005")
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--schemes", default="0,1", help="indices into SCHEMES (default: 0,1)")
    ap.add_argument("--case", default="report", choices=sorted(CASES))
    ap.add_argument("--first", type=int, default=2, help="the first cycle of the means")
    ap.add_argument("--json")
    args = ap.parse_args()
    dts = [float(x) for x in args.dts.split(",")]
    schemes = [SCHEMES[int(i)] for i in args.schemes.split(",")]
    jobs = [(dt, s, n, r, args.cycles, args.case, args.first) for (_, s, n) in schemes for dt in dts for r in range(args.replicas)]
    with ProcessPoolExecutor(args.workers) as pool:
        results = list(pool.map(one_run, jobs))
    rows, k = [], 0
    print("| scheme | dt | CT | CP | spread CT | spread CP |")
    print("|---|---|---|---|---|---|")
    for label, _, _ in schemes:
        for dt in dts:
            r = np.array(results[k:k + args.replicas])
            k += args.replicas
            mean, sd = r.mean(axis=0), r.std(axis=0, ddof=1)
            se = sd / math.sqrt(len(r))
            rows.append({"scheme": label, "dt": dt, "ct": mean[0], "ct_se": se[0], "cp": mean[1], "cp_se": se[1],
                         "ct_runs": r[:, 0].tolist(), "cp_runs": r[:, 1].tolist()})
            print(f"| {label} | {dt} | {mean[0]:.4f} ± {se[0]:.4f} | {mean[1]:.4f} ± {se[1]:.4f} | "
                  f"{100 * sd[0] / abs(mean[0]):.1f} % | {100 * sd[1] / abs(mean[1]):.1f} % |", flush=True)
    if args.json:
        with open(args.json, "w", encoding="utf-8") as f:
            json.dump(rows, f, indent=1)


if __name__ == "__main__":
    main()
