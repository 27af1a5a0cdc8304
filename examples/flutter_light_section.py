"""Explicit staggered against implicit coupling for light sections, where the aerofoil's apparent
mass is comparable with the structure's: the NACA-685 flap (r_beta^2 = 0.0012) at its flutter speed,
and the Lee-Price-Wong geometry made light (mu = 2, 1) at U* = 2 (below its flutter speed).

    NUMBA_NUM_THREADS=1 nice -n 10 python examples/flutter_light_section.py \
        --out docs/flutter/data/light_sections.json --plot docs/flutter/light_sections.png

With --mu-scan, the Lee-Price-Wong geometry over a range of mass ratios instead: whether the explicit
master survives 40 c/U at U* = 2, and, where the section has a flutter point, the growth rate and
frequency of both masters there (k dt = 0.02, 8 flutter periods):

    NUMBA_NUM_THREADS=1 nice -n 10 python examples/flutter_light_section.py --mu-scan \
        --out docs/flutter/data/mass_ratio_scan.json
"""

import argparse
import json
import math
import sys
from dataclasses import replace
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).parent))
from flutter_sections import LPW, NACA685  # noqa: E402

from ldvm_cosim.coupling import CouplingDiverged  # noqa: E402
from ldvm_cosim.flutter import flutter_exact  # noqa: E402
from ldvm_cosim.flutter.time_domain import coupled_run, growth_rate, linear_reference  # noqa: E402


def cases():
    lin = flutter_exact(NACA685)
    yield "NACA-685 with flap, U* = U*_F", NACA685, lin.flutter_speed, lin.reduced_frequency, 10.0
    for mu in (2.0, 1.0):
        yield f"Lee-Price-Wong geometry, mu = {mu:g}, U* = 2", replace(LPW, mu=mu), 2.0, 0.3, 10.0


def mass_ratio_scan(out):
    rows = []
    for mu in (2.5, 3.0, 3.5, 4.0):
        for dt in (0.0667, 0.0333):
            row = {"mu": mu, "speed_index": 2.0, "dt": dt, "master": "explicit", "duration": 40.0}
            try:
                coupled_run(replace(LPW, mu=mu), 2.0, dt=dt, duration=40.0, master="explicit")
                row["survived"] = True
            except CouplingDiverged as exc:
                row.update(survived=False, diverged_at_step=exc.step)
            rows.append(row)
            print(json.dumps(row), flush=True)
    for mu in (5.0, 10.0, 20.0):
        params = replace(LPW, mu=mu)
        lin = linear_reference(params)
        for master in ("explicit", "implicit"):
            hist, sec = coupled_run(params, lin.flutter_speed, dt=0.02 / lin.reduced_frequency,
                                    duration=8 * math.pi / lin.reduced_frequency, master=master)
            g = growth_rate(hist, sec.omega_alpha, sec.semichord)
            row = {"mu": mu, "speed_index": lin.flutter_speed, "linear_method": lin.method, "master": master,
                   "k_dt": 0.02, "sigma": g.sigma, "frequency_ratio": g.frequency,
                   "mean_iterations": hist.mean_iterations}
            rows.append(row)
            print(json.dumps(row), flush=True)
    if out:
        out.parent.mkdir(parents=True, exist_ok=True)
        out.write_text(json.dumps(rows, indent=1))


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--k-dt", type=float, nargs="+", default=[0.04, 0.02, 0.01])
    ap.add_argument("--out", type=Path)
    ap.add_argument("--plot", type=Path)
    ap.add_argument("--mu-scan", action="store_true")
    args = ap.parse_args()
    if args.mu_scan:
        mass_ratio_scan(args.out)
        return
    rows, traces = [], []
    for label, params, u, k, periods in cases():
        for kdt in args.k_dt:
            dt = kdt / k
            duration = periods * math.pi / k
            for master in ("explicit", "implicit"):
                row = {"case": label, "speed_index": u, "k_dt": kdt, "dt": dt, "master": master}
                try:
                    hist, _ = coupled_run(params, u, dt=dt, duration=duration, master=master)
                    tail = hist["alpha"][-len(hist) // 10:]
                    row.update(steps=len(hist), max_alpha_deg=float(np.degrees(np.max(np.abs(hist["alpha"])))),
                               final_alpha_amplitude_deg=float(np.degrees(np.max(np.abs(tail)))),
                               mean_iterations=hist.mean_iterations, max_iterations=hist.max_iterations,
                               unconverged_steps=hist.unconverged_steps)
                except CouplingDiverged as exc:
                    hist = exc.history
                    row.update(diverged_at_step=exc.step, diverged_at_t=exc.step * dt, error=str(exc.__cause__))
                rows.append(row)
                print(json.dumps(row), flush=True)
                if kdt == args.k_dt[len(args.k_dt) // 2]:
                    traces.append((label, master, hist, row.get("diverged_at_step"), row.get("diverged_at_t")))
    if args.out:
        args.out.parent.mkdir(parents=True, exist_ok=True)
        args.out.write_text(json.dumps(rows, indent=1))
    if args.plot:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        labels = list(dict.fromkeys(t[0] for t in traces))
        fig, axes = plt.subplots(1, len(labels), figsize=(5 * len(labels), 3.8), squeeze=False)
        for ax, label in zip(axes[0], labels, strict=True):
            for _, master, hist, blew_up, t_refused in [t for t in traces if t[0] == label]:
                t = hist.with_initial("t")
                size = np.sqrt((hist.with_initial("h") / 0.5) ** 2 + hist.with_initial("alpha") ** 2
                               + hist.with_initial("beta") ** 2)
                text = master if blew_up is None else f"{master}: refused at step {blew_up} (t = {t_refused:.2f})"
                ax.semilogy(t, np.maximum(size, 1e-8), lw=0.8, marker="." if blew_up else None, ms=3, label=text)
            ax.set_title(label, fontsize=9)
            ax.set_xlabel("t [c/U]")
            ax.set_ylabel("|(h/b, α, β)| [rad]")
            ax.grid(alpha=0.3, which="both")
            ax.legend(fontsize=8)
        kdt = args.k_dt[len(args.k_dt) // 2]
        fig.suptitle(f"Light sections: explicit staggered vs implicit coupling (k dt = {kdt:g})", fontsize=10)
        fig.tight_layout()
        args.plot.parent.mkdir(parents=True, exist_ok=True)
        fig.savefig(args.plot, dpi=130)


if __name__ == "__main__":
    main()
