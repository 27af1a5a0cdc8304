"""The validation report: a markdown page with figures, rerun by ``ldvm-cosim validate``.

Sections: the five Theodorsen cases of the 2016 flap study (time histories against theory), the
small-amplitude first-harmonic errors at two time steps and two node counts, the effect of each
change from the classic formulation to the convergent default, the Wagner curve, Garrick's η(k),
and the convergence of an LEV-shedding case with the time step. Every number on the page is
computed by this module when it runs.
"""

from __future__ import annotations

import math
import time
from dataclasses import replace
from pathlib import Path

import numpy as np

from ..analysis import cycle_analysis
from ..aero.config import CLASSIC, CONVERGED, SolverConfig
from ..motion import anderson
from ..simulate import simulate
from ..studies.plotting import pyplot
from ..theory.garrick import garrick_plunge
from ..theory.wagner import wagner
from .cases import MERCHANT_CASES, WAGNER_S, garrick_case, harmonic_case, wagner_at, wagner_case

__all__ = ["write_report"]

DEG = math.radians(1.0)


def _fmt(z: complex) -> str:
    """A complex number as ``+re +imi`` with four decimals."""
    return f"{z.real:+.4f} {z.imag:+.4f}i"


def _pct(x: float) -> str:
    """A fraction as a percentage with two decimals."""
    return f"{100 * x:.2f} %"


# ------------------------------------------------------------------------------------------ sections
def merchant_section(out: Path, log) -> str:
    """The five Theodorsen cases of the 2016 flap study: time histories against theory, and their errors.

    Parameters
    ----------
    out : Path
        The report directory (the figure is written there).
    log : callable
        Called with a line of text per case.

    Returns
    -------
    str
        The section's markdown.
    """
    plt = pyplot(style=None)
    fig, axes = plt.subplots(5, 3, figsize=(12, 13), sharex=True)
    rows = []
    for i, (name, c) in enumerate(MERCHANT_CASES.items()):
        log(f"Theodorsen case {name}")
        r = harmonic_case(3.93, alpha0=math.radians(c["alpha0"]), h0=c["h0"], beta0=math.radians(c["beta0"]),
                          pivot=0.2, hinge=c["hinge"], cycles=6, dt=0.015)
        h = r.history
        t = h["t"]
        w = r.omega
        last = t > t[-1] - 2 * 2 * math.pi / w
        e = r.errors
        rows.append(f"| {name} | {c['alpha0']}° | {c['h0']} | {c['beta0']}° | {c['hinge'] or 'none'} | "
                    f"{_pct(e['cl'])} | {_pct(e['cm'])} | {_pct(e['ch']) if 'ch' in e else '–'} |")
        for j, (key, ref) in enumerate((("cl", r.ref.cl), ("cm", r.ref.cm), ("ch", r.ref.ch))):
            ax = axes[i, j]
            ax.plot(t[last], h[key][last], lw=1.6, label="LDVM (this solver)")
            if ref is not None:
                ax.plot(t[last], np.real(ref * np.exp(1j * w * t[last])), "k--", lw=1.0, label="Theodorsen")
            ax.set_ylabel(f"{name}: {key.upper()[0]}{key[1:]}")
            ax.grid(alpha=0.3)
            if i == 0 and j == 0:
                ax.legend(fontsize=8)
    for ax in axes[-1]:
        ax.set_xlabel("t U/c")
    fig.suptitle("Theodorsen cases of the 2016 flap study, k = 3.93, pivot 0.2c (last two cycles)")
    fig.tight_layout()
    fig.savefig(out / "theodorsen_cases.png", dpi=110)
    plt.close(fig)
    return "\n".join([
        "## Theodorsen cases A–E (k = 3.93, pivot 0.2c, hinge 0.5c, zero phases)",
        "",
        "Finite amplitude, so the nonlinear solver need not equal linear theory; LEV shedding off, dt = 0.015, N = 70. "
        "First-harmonic error of the last cycle (error measure: |C − C_ref| / max(|C_ref|, floor), floors |Cl_ref|, "
        "0.25|Cl_ref|, 0.05|Cl_ref|).",
        "",
        "| case | α0 | h0/c | β0 | hinge | Cl error | Cm error | Ch error |",
        "|---|---|---|---|---|---|---|---|",
        *rows,
        "",
        "![Theodorsen cases](theodorsen_cases.png)",
        "",
    ])


SMALL_CASES = {
    "pitch c/4, k = 0.5": dict(k=0.5, alpha0=DEG, pivot=0.25),
    "pitch c/4, k = 1.0": dict(k=1.0, alpha0=DEG, pivot=0.25),
    "plunge, k = 0.5": dict(k=0.5, h0=0.01, pivot=0.25),
    "flap 0.75c, k = 3.93": dict(k=3.93, beta0=DEG, pivot=0.2, hinge=0.75, cycles=6),
}


def convergence_section(out: Path, log, include_k01: bool) -> str:
    """The small-amplitude first-harmonic errors at two time steps and two node counts.

    Parameters
    ----------
    out : Path
        The report directory.
    log : callable
        Called with a line of text per run.
    include_k01 : bool
        Add the pitch case at k = 0.1.

    Returns
    -------
    str
        The section's markdown.
    """
    cases = dict(SMALL_CASES)
    if include_k01:
        cases = {"pitch c/4, k = 0.1": dict(k=0.1, alpha0=DEG, pivot=0.25), **cases}
    settings = [("dt 0.015, N 70", dict(dt=0.015, n_nodes=70)), ("dt 0.0075, N 70", dict(dt=0.0075, n_nodes=70)),
                ("dt 0.015, N 140", dict(dt=0.015, n_nodes=140, n_fourier=70))]
    rows = []
    for name, kw in cases.items():
        kw = dict(kw)
        k = kw.pop("k")
        cells = []
        for label, s in settings:
            log(f"convergence: {name}, {label}")
            e = harmonic_case(k, **kw, **s).errors
            cells.append(" / ".join(_pct(e[q]) for q in ("cl", "cm", "ch") if q in e))
        rows.append(f"| {name} | " + " | ".join(cells) + " |")
    return "\n".join([
        "## Small amplitude: first-harmonic errors against Theodorsen",
        "",
        "1° (or h0/c = 0.01), LEV off, first harmonic of the last of 4 cycles (6 for the flap). Cells: Cl / Cm (/ Ch) "
        "error. The default suite's tolerances at dt = 0.015, N = 70: pitch and plunge Cl ≤ 0.5 %, Cm ≤ 1 %; "
        "flap Cl ≤ 1.5 %, Cm ≤ 2 %, Ch ≤ 3.5 %, halving with dt (first order).",
        "",
        "| case | " + " | ".join(label for label, _ in settings) + " |",
        "|---|" + "---|" * len(settings),
        *rows,
        "",
    ])


def ablation_section(out: Path, log) -> str:
    """The effect of each change from the classic formulation to the convergent default, one at a time.

    Parameters
    ----------
    out : Path
        The report directory.
    log : callable
        Called with a line of text per scheme.

    Returns
    -------
    str
        The section's markdown.
    """
    steps = [
        ("classic (published codes)", CLASSIC),
        ("+ point TEVs on the plate", replace(CLASSIC, plate_core_tev=0.0)),
        ("+ newest TEV at 0.2324, first at 0.30 U dt", replace(CLASSIC, plate_core_tev=0.0, tev_fraction=0.2324,
                                                                    tev_first_offset=0.30)),
        ("+ BDF2 for dA_n/dt", replace(CLASSIC, plate_core_tev=0.0, tev_fraction=0.2324, tev_first_offset=0.30,
                                                 rate_order=2)),
        ("+ 11/64 in the closed-form moment", replace(CLASSIC, plate_core_tev=0.0, tev_fraction=0.2324,
                                                               tev_first_offset=0.30, rate_order=2, cm_a1_coeff=11 / 64)),
        ("+ piecewise integration at the hinge", replace(CLASSIC, plate_core_tev=0.0, tev_fraction=0.2324,
                                                                  tev_first_offset=0.30, rate_order=2, cm_a1_coeff=11 / 64,
                                                                  split_at_hinge=True, pressure_loads=True)),
        ("converged default (+ AB2, LEV terms)", CONVERGED),
    ]
    rows = []
    for label, scheme in steps:
        log(f"ablation: {label}")
        s, ratio, _ = wagner_case(alpha=DEG, s_max=2.0, dt=0.015, scheme=scheme)
        w1 = wagner_at(s, ratio, [1.0])[0]
        ep = harmonic_case(0.5, alpha0=DEG, pivot=0.25, dt=0.015, scheme=scheme).errors
        ef = harmonic_case(3.93, beta0=DEG, pivot=0.2, hinge=0.75, dt=0.015, cycles=6, scheme=scheme).errors
        rows.append(f"| {label} | {100 * (w1 / 0.60061 - 1):+.2f} % | {_pct(ep['cl'])} | {_pct(ep['cm'])} | "
                    f"{_pct(ef['cl'])} | {_pct(ef['ch'])} |")
    return "\n".join([
        "## From the classic formulation to the convergent default, one change at a time",
        "",
        "Each row adds one choice of the formulation (docs/formulation.md §11) to the one above. Wagner: Cl/(2πα) at s = 1 against 0.60061. Pitch: c/4, k = 0.5. "
        "Flap: hinge 0.75c, k = 3.93. dt = 0.015, N = 70.",
        "",
        "| scheme | Wagner s = 1 | pitch Cl | pitch Cm | flap Cl | flap Ch |",
        "|---|---|---|---|---|---|",
        *rows,
        "",
    ])


def wagner_section(out: Path, log) -> str:
    """The Wagner curve: impulsive start at α = 1°, converged and classic schemes against the exact φ(s).

    Parameters
    ----------
    out : Path
        The report directory (the figure is written there).
    log : callable
        Called with a line of text.

    Returns
    -------
    str
        The section's markdown.
    """
    plt = pyplot(style=None)
    log("Wagner")
    s, ratio, exact = wagner_case(alpha=DEG, s_max=20.0, dt=0.015)
    sc, rc, _ = wagner_case(alpha=DEG, s_max=20.0, dt=0.015, scheme="classic")
    got = wagner_at(s, ratio)
    fig, ax = plt.subplots(figsize=(7, 4.2))
    ax.plot(s, exact, "k-", lw=1.2, label="Wagner (exact)")
    ax.plot(s, wagner(s, "jones"), "k:", lw=1.0, label="Jones approximation")
    ax.plot(s, ratio, lw=1.5, label="LDVM, converged scheme")
    ax.plot(sc, rc, lw=1.0, alpha=0.8, label="LDVM, classic scheme")
    ax.set_xlabel("s = 2Ut/c")
    ax.set_ylabel("Cl / (2πα)")
    ax.set_ylim(0.4, 1.05)
    ax.grid(alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(out / "wagner.png", dpi=110)
    plt.close(fig)
    ref = wagner(np.array(WAGNER_S))
    rows = [f"| {sv:g} | {r:.5f} | {g:.5f} | {100 * (g / r - 1):+.3f} % |" for sv, r, g in zip(WAGNER_S, ref, got)]
    return "\n".join([
        "## Wagner: impulsive start at α = 1°",
        "",
        "| s | exact | LDVM | error |",
        "|---|---|---|---|",
        *rows,
        "",
        "![Wagner](wagner.png)",
        "",
    ])


def garrick_section(out: Path, log) -> str:
    """Garrick's η(k): pure plunge h0/c = 0.01, thrust and power against Garrick (1936).

    Parameters
    ----------
    out : Path
        The report directory (the figure is written there).
    log : callable
        Called with a line of text per k.

    Returns
    -------
    str
        The section's markdown.
    """
    plt = pyplot(style=None)
    ks = [0.2, 0.35, 0.5, 0.75, 1.0, 1.5, 2.0]
    got = []
    for k in ks:
        log(f"Garrick k = {k}")
        dt = 0.015 if k <= 0.5 else 0.0075
        r = garrick_case(k, h0=0.01, cycles=4, dt=dt)
        got.append((k, dt, r["ct"], r["cp"], r["eta"], r["ct_ref"], r["cp_ref"], r["eta_ref"]))
    kk = np.linspace(0.02, 2.2, 200)
    g = garrick_plunge(kk, 0.01)
    fig, ax = plt.subplots(figsize=(7, 4.2))
    ax.plot(kk, g.eta, "k-", label="Garrick (1936)")
    ax.plot([r[0] for r in got], [r[4] for r in got], "o", label="LDVM, cycle analysis")
    ax.set_xlabel("k = ωc/2U")
    ax.set_ylabel("propulsive efficiency η")
    ax.grid(alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(out / "garrick.png", dpi=110)
    plt.close(fig)
    rows = [f"| {k:g} | {dt:g} | {100 * (ct / ctr - 1):+.3f} % | {100 * (cp / cpr - 1):+.3f} % | {eta:.4f} | {etar:.4f} |"
            for k, dt, ct, cp, eta, ctr, cpr, etar in got]
    return "\n".join([
        "## Garrick: pure plunge h0/c = 0.01",
        "",
        "Mean thrust CT = −mean(Cd), input power CP = −mean(Cl ḣ/U) over the 4th cycle.",
        "",
        "| k | dt | CT error | CP error | η (LDVM) | η (Garrick) |",
        "|---|---|---|---|---|---|",
        *rows,
        "",
        "![Garrick](garrick.png)",
        "",
    ])


def lev_section(out: Path, log, dts=(0.015, 0.0125, 0.01, 0.0075)) -> str:
    """The convergence of an LEV-shedding case with the time step.

    Parameters
    ----------
    out : Path
        The report directory (the figure is written there).
    log : callable
        Called with a line of text per run.
    dts : sequence of float, optional
        The time steps [c/U].

    Returns
    -------
    str
        The section's markdown.
    """
    plt = pyplot(style=None)
    kin = anderson(0.75, math.radians(38.1), math.radians(75), 0.355, reading="pitch_amplitude",
                   strouhal_basis="heave")
    motion = kin.motion()
    period = 2 * math.pi / kin.omega
    rows, hist_plot = [], {}
    for lc in (0.11, 0.19):
        res = []
        for dt in dts:
            log(f"LEV case, LESP_crit {lc}, dt {dt}")
            cfg = SolverConfig(pivot=1 / 3, lesp_crit=lc, dt=dt)
            h = simulate(cfg, motion, duration=6 * period)
            ca = cycle_analysis(h, period, cycles=(3, 6))
            res.append((dt, ca.ct, ca.cp, ca.eta, float(np.max(np.abs(h["cl"][1:]))), int(h["n_lev"][-1])))
            if dt in (dts[0], dts[-1]):
                hist_plot[(lc, dt)] = h
        ct_m = np.mean([r[1] for r in res])
        cp_m = np.mean([r[2] for r in res])
        for dt, ct, cp, eta, mx, nlev in res:
            rows.append(f"| {lc} | {dt} | {ct:.4f} ({100 * (ct / ct_m - 1):+.1f} %) | {cp:.4f} ({100 * (cp / cp_m - 1):+.1f} %) "
                        f"| {eta:.3f} | {mx:.2f} | {nlev} |")
    fig, axes = plt.subplots(2, 1, figsize=(9, 6), sharex=True)
    for ax, lc in zip(axes, (0.11, 0.19)):
        for dt in (dts[0], dts[-1]):
            h = hist_plot[(lc, dt)]
            ax.plot(h["t"] / period, h["cl"], lw=0.9, label=f"dt = {dt}")
        ax.set_ylabel(f"Cl, LESP_crit {lc}")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    axes[-1].set_xlabel("t / T")
    fig.suptitle("h0/c = 0.75, θ0 = 38.1°, ψ = 75°, St = 0.355, pivot c/3, flat plate")
    fig.tight_layout()
    fig.savefig(out / "lev_convergence.png", dpi=110)
    plt.close(fig)
    return "\n".join([
        "## LEV shedding: convergence with the time step",
        "",
        "h0/c = 0.75, θ0 = 38.1°, ψ = 75°, St = 0.355, pivot c/3, flat plate; means over cycles 3–6, in brackets the "
        "deviation from the average over the four time steps (target ±5 %).",
        "",
        "| LESP_crit | dt | CT | CP | η | max abs Cl | LEVs |",
        "|---|---|---|---|---|---|---|",
        *rows,
        "",
        "![LEV convergence](lev_convergence.png)",
        "",
    ])


def write_report(out: str | Path = "docs/validation", quick: bool = False, log=print) -> Path:
    """Run every section and write ``out/README.md`` with its figures.

    Parameters
    ----------
    out : str or Path, optional
        The report directory (created if needed).
    quick : bool, optional
        Skip the slow parts (k = 0.1; the node-count column's 140-node runs stay; the LEV case at two
        time steps).
    log : callable, optional
        Called with a line of text per run.

    Returns
    -------
    Path
        ``out/README.md``.
    """
    from .. import __version__

    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    t0 = time.perf_counter()
    parts = [
        "# Validation report",
        "",
        f"Generated by `ldvm-cosim validate{' --quick' if quick else ''}` (ldvm-cosim {__version__}). "
        "Every number below was computed by that run.",
        "",
        "The model these cases check is written out in [docs/formulation.md](../formulation.md).",
        "",
        convergence_section(out, log, include_k01=not quick),
        wagner_section(out, log),
        garrick_section(out, log),
        ablation_section(out, log),
        merchant_section(out, log),
        lev_section(out, log, dts=(0.015, 0.0075) if quick else (0.015, 0.0125, 0.01, 0.0075)),
    ]
    parts.append(f"_Run time: {time.perf_counter() - t0:.0f} s._\n")
    path = out / "README.md"
    path.write_text("\n".join(parts))
    return path
