"""Time-step convergence of ensemble-mean CT and CP in a heavy-shedding case, for several schemes.

The cases and the ensembles are those of :mod:`ldvm_cosim.validation.lev` (``--case heavy``: the
validation report's LEV case, h0/c 0.75, pitch amplitude 38.1°, ψ 75°, St 0.355; ``--case st045``:
h0/c 0.75, α0 15° (first-harmonic reading), ψ 90°, St 0.45; both on the heave basis, pivot c/3,
LESP_crit 0.11, far wake managed). Each ensemble: ``--replicas`` runs 1e-9 rad apart, ``--cycles``
cycles, means over cycles ``--first`` to the last; printed as the ensemble mean ± its standard
error, the replicas' spread and, beside it, the standard error one run states for itself (root mean
square over the runs, relative to the mean), with the observed order of a fit C∞ + a dt^p over
three or more dt.

    PYTHONPATH=. python examples/lev_dt_convergence.py [--case heavy] [--replicas 4] [--cycles 7]
        [--first 2] [--dts 0.015,0.005] [--schemes 0,1] [--workers 2] [--json out.json]
"""

from __future__ import annotations

import argparse
import json

from ldvm_cosim.validation.lev import CASES, ensemble, observed_order

#: (label, config overrides)
SCHEMES = (("default (AB2), 70 nodes", {}),
           ("Euler LEVs, AB2 TEVs, 140 nodes", {"scheme": {"lev_convection": "euler"}, "n_nodes": 140}),
           ("default (AB2), 140 nodes", {"n_nodes": 140}),
           ("Euler LEVs, AB2 TEVs, 70 nodes", {"scheme": {"lev_convection": "euler"}}),
           ("cores spreading, nu_eff 1e-4 Uc", {"scheme": {"core_spreading": 1e-4}}),
           ("cores spreading, nu_eff 1e-3 Uc", {"scheme": {"core_spreading": 1e-3}}),
           ("cores spreading, nu_eff 1e-2 Uc", {"scheme": {"core_spreading": 1e-2}}),
           ("LEVs amalgamated, tolerance 1e-4", {"scheme": {"lev_merge_tolerance": 1e-4}}),
           ("LEVs amalgamated, tolerance 1e-3", {"scheme": {"lev_merge_tolerance": 1e-3}}),
           ("no flux through the wall near it", {"scheme": {"near_wall": "no_flux"}}),
           ("swept-back TEVs with the full plate core", {"scheme": {"plate_core_swept_tev": True}}),
           ("wake core 0.03c", {"core_radius": 0.03}),
           ("wake core 0.04c", {"core_radius": 0.04}))


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--case", default="heavy", choices=sorted(c for c in CASES if c != "reference"))
    ap.add_argument("--replicas", type=int, default=4)
    ap.add_argument("--cycles", type=int, default=7)
    ap.add_argument("--first", type=int, default=2, help="the first cycle of the means")
    ap.add_argument("--dts", default="0.015,0.005")
    ap.add_argument("--schemes", default="0", help="indices into SCHEMES (default: 0)")
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--json")
    args = ap.parse_args()
    dts = [float(x) for x in args.dts.split(",")]
    schemes = [SCHEMES[int(i)] for i in args.schemes.split(",")]
    specs = [(args.case, dt, o) for _, o in schemes for dt in dts]
    ens = ensemble(specs, replicas=args.replicas, cycles=args.cycles, first=args.first, workers=args.workers)
    rows = []
    print("| scheme | dt | CT | CP | η | spread CT | spread CP | one run's SE, CT / CP |")
    print("|---|---|---|---|---|---|---|---|")
    for i, (label, _) in enumerate(schemes):
        block = ens[i * len(dts):(i + 1) * len(dts)]
        for e in block:
            m, se, sp = e.mean, e.stderr, e.spread
            rs = e.run_stderr
            rows.append({"scheme": label, "dt": e.dt, "ct": m[0], "ct_se": se[0], "cp": m[1], "cp_se": se[1],
                         "eta": m[2], "eta_se": se[2], "runs": e.runs.tolist(), "stated": e.stated.tolist()})
            print(f"| {label} | {e.dt} | {m[0]:.4f} ± {se[0]:.4f} | {m[1]:.4f} ± {se[1]:.4f} | {m[2]:.4f} ± {se[2]:.4f} "
                  f"| {100 * sp[0]:.1f} % | {100 * sp[1]:.1f} % | {100 * rs[0] / abs(m[0]):.1f} % / "
                  f"{100 * rs[1] / abs(m[1]):.1f} % |", flush=True)
        if len(block) >= 3:
            for j, name in ((0, "CT"), (1, "CP")):
                p, lim = observed_order([e.dt for e in block], [e.mean[j] for e in block])
                print(f"{label}: {name} observed order p = {p:.2f}, limit {lim:.4f}")
    if args.json:
        with open(args.json, "w", encoding="utf-8") as f:
            json.dump(rows, f, indent=1)


if __name__ == "__main__":
    main()
