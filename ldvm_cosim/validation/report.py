"""The validation report: a markdown page with figures, rerun by ``ldvm-cosim validate``.

Sections: the five Theodorsen cases of the 2016 flap study (time histories against theory), the
small-amplitude first-harmonic errors at two time steps and two node counts, the effect of each
change from the classic formulation to the convergent default, the Wagner curve, Garrick's η(k),
camber modes and the flap against the linear theory of a harmonic deformation (loads, thrust and
power), the LEV-shedding regime as ensembles of replicas (the loads' smoothness, the cycle means' convergence
with the time step and their spread, the regularisation of the vortex sheet), and gusts: Küssner's function for a
sharp-edged gust at two time steps, Sears' first harmonic, and the coupled typical section's peak
response against the 1 − cos gradient length, against a linear reference. Every number on the page
is computed by this module when it runs.
"""

from __future__ import annotations

import math
import time
from dataclasses import replace
from pathlib import Path

import numpy as np

from ..aero.config import CLASSIC, CONVERGED
from ..studies.plotting import pyplot
from ..theory.garrick import garrick_plunge
from ..theory.wagner import wagner
from .cases import MERCHANT_CASES, WAGNER_S, garrick_case, harmonic_case, wagner_at, wagner_case

__all__ = ["write_report", "deformation_section", "gust_section"]

DEG = math.radians(1.0)


def _save_figure(plt, fig, path) -> None:
    """Lay out, write (110 dpi) and close a report figure."""
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def _label(ax, xlabel: str, ylabel: str) -> None:
    """Axis labels and a light grid, the report's style."""
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.grid(alpha=0.3)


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
    _save_figure(plt, fig, out / "theodorsen_cases.png")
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
    _save_figure(plt, fig, out / "wagner.png")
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
    _label(ax, "k = ωc/2U", "propulsive efficiency η")
    ax.legend()
    _save_figure(plt, fig, out / "garrick.png")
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


# ------------------------------------------------------------------------------------------ deformation
def _worst(rows, attr: str):
    """The row of ``rows`` with the largest ``attr``, and that value."""
    row = max(rows, key=lambda r: getattr(r, attr))
    return row, getattr(row, attr)


def _within(ok: bool) -> str:
    return "within" if ok else "**outside**"


def _deformation_figure(path: Path, modes, cases) -> None:
    """Bars of each error against its target: the modes' Cl, Cm and C_Q (left), CT and CP (right)."""
    from .deformation import CL_TARGET, CM_TARGET, MEAN_TARGET, Q_FORCE_TARGET

    plt = pyplot(style=None)
    fig, (ax_m, ax_p) = plt.subplots(1, 2, figsize=(13, 5.2), gridspec_kw={"width_ratios": [max(len(modes), 1),
                                                                                            max(len(cases), 1)]})
    x = np.arange(len(modes))
    for j, (attr, label) in enumerate((("cl", "Cl"), ("cm", "Cm"), ("q_force", "C_Q"))):
        ax_m.bar(x + (j - 1) * 0.27, [100 * getattr(r, attr) for r in modes], 0.27, label=label, color=f"C{j}")
    ax_m.axhline(100 * CL_TARGET, color="C0", ls="--", lw=1.0, label=f"Cl target {100 * CL_TARGET:g} %")
    ax_m.axhline(100 * CM_TARGET, color="0.3", ls="--", lw=1.0,
                 label=f"Cm target {100 * CM_TARGET:g} %, C_Q {100 * Q_FORCE_TARGET:g} %")
    ax_m.set_xticks(x, [f"{r.mode}, k = {r.k:g}" for r in modes], rotation=40, ha="right", fontsize=7)
    ax_m.set_ylim(0.0, 130 * max([CL_TARGET, CM_TARGET, Q_FORCE_TARGET]
                                 + [getattr(r, a) for r in modes for a in ("cl", "cm", "q_force")]))
    ax_m.set_ylabel("first-harmonic error [%]")
    ax_m.set_title("camber modes alone, q0 = 0.005", fontsize=10)
    x = np.arange(len(cases))
    for j, (attr, label) in enumerate((("ct_error", "CT"), ("cp_error", "CP"))):
        ax_p.bar(x + (j - 0.5) * 0.38, [100 * getattr(r, attr) for r in cases], 0.38, label=label, color=f"C{j + 3}")
    ax_p.axhline(100 * MEAN_TARGET, color="0.3", ls="--", lw=1.0, label=f"target {100 * MEAN_TARGET:g} %")
    ax_p.set_xticks(x, [f"{r.case}, k = {r.k:g}" for r in cases], rotation=40, ha="right", fontsize=7)
    ax_p.set_ylim(0.0, 130 * max([MEAN_TARGET] + [getattr(r, a) for r in cases for a in ("ct_error", "cp_error")]))
    ax_p.set_ylabel("error of the cycle mean [%]")
    ax_p.set_title("heave 0.02c with a flap or a mode: mean thrust and power", fontsize=10)
    for ax in (ax_m, ax_p):
        ax.grid(alpha=0.3, axis="y")
        ax.legend(fontsize=7, loc="upper center", ncols=3)
    fig.suptitle("LDVM against linear thin-aerofoil theory (Küssner–Schwarz): dt = 0.015, N = 70, last of 4 cycles")
    _save_figure(plt, fig, path)


def deformation_section(out: Path, log, quick: bool = False, modes=None, mode_ks=None, cases=None, case_ks=None,
                        with_equivalences: bool = True) -> str:
    """Camber modes and the flap against the linear theory of a harmonic deformation.

    The runs are :mod:`ldvm_cosim.validation.deformation`'s (the tables of
    docs/validation/deformation_theory.md): each mode alone (Cl, Cm, C_Q), heave with a flap or a
    mode (mean CT and CP, and the suction and pressure parts of CT), and the equivalences of a
    uniform mode with heave, of a flap-shaped mode with the flap and of a table with a callable.

    Parameters
    ----------
    out : Path
        The report directory (the figure ``deformation_theory.png`` is written there).
    log : callable
        Called with a line of text per run.
    quick : bool, optional
        k = 1 only in both grids (instead of :data:`~ldvm_cosim.validation.deformation.K_MODES` and
        :data:`~ldvm_cosim.validation.deformation.K_PROPULSION`).
    modes, cases : sequence of str, optional
        Keys of :data:`~ldvm_cosim.validation.deformation.MODES` and
        :data:`~ldvm_cosim.validation.deformation.PROPULSION` (default: all).
    mode_ks, case_ks : sequence of float, optional
        The reduced frequencies of each grid, instead of those ``quick`` chooses.
    with_equivalences : bool, optional
        Run the equivalences (six runs at k = 1).

    Returns
    -------
    str
        The section's markdown.
    """
    from . import deformation as d

    modes = tuple(d.MODES if modes is None else modes)
    cases = tuple(d.PROPULSION if cases is None else cases)
    mode_ks = tuple(((1.0,) if quick else d.K_MODES) if mode_ks is None else mode_ks)
    case_ks = tuple(((1.0,) if quick else d.K_PROPULSION) if case_ks is None else case_ks)
    mode_rows, case_rows = [], []
    for name in modes:
        for k in mode_ks:
            log(f"deformation: {name}, k = {k:g}")
            mode_rows.append(d.mode_errors(name, k))
    for case in cases:
        for k in case_ks:
            log(f"deformation: heave + {case}, k = {k:g}")
            case_rows.append(d.propulsion_case(case, k))
    equiv = []
    if with_equivalences:
        log("deformation: equivalences, k = 1")
        equiv = d.equivalences(1.0)
    _deformation_figure(out / "deformation_theory.png", mode_rows, case_rows)

    def ks(values):
        return ", ".join(f"{k:g}" for k in values)

    quick_note = ("`--quick` runs k = 1 only; the full report adds "
                  f"k = {ks(k for k in d.K_MODES if k != 1.0)} for the modes and "
                  f"k = {ks(k for k in d.K_PROPULSION if k != 1.0)} for the thrust and power.")
    lines = [
        "## Camber modes and flap against linear theory",
        "",
        "Reference: the classical (Küssner–Schwarz) linear pressure jump of a harmonic motion of the camber line "
        "z = h − α(x − x_p) − β(x − x_b)H(x − x_b) + c Σ q_j φ_j (`ldvm_cosim.theory.thin_aerofoil`; derivation, signs "
        "and the theory's own checks in [deformation_theory.md](deformation_theory.md)). LDVM: LEV off, N = 70, "
        "dt = 0.015, pivot 0.25c, 4 cycles from rest, read over the last cycle (`ldvm_cosim.validation.deformation`). "
        f"This run: k = {ks(mode_ks)} for the modes, k = {ks(case_ks)} for the thrust and power; {quick_note}",
        "",
    ]
    if mode_rows:
        worst = {attr: _worst(mode_rows, attr) for attr in ("cl", "cm", "q_force")}
        ok = all(r.met() for r in mode_rows)
        lines += [
            "Each mode alone, q0 = 0.005: errors |Y − Y_ref| / |Y_ref| (%) of the first harmonics of Cl, Cm (pivot 0.25c) "
            "and the generalised force C_Q = ∫ΔC_p φ d(x/c).",
            "",
            *d.modes_table(mode_rows),
            "",
            "The largest errors are " + ", ".join(
                f"{label} {100 * v:.2f} % ({r.mode}, k = {r.k:g})"
                for label, (r, v) in zip(("Cl", "Cm", "C_Q"), worst.values()))
            + f": {_within(ok)} the targets Cl {100 * d.CL_TARGET:g} %, Cm {100 * d.CM_TARGET:g} % "
            f"and C_Q {100 * d.Q_FORCE_TARGET:g} %.",
            "",
        ]
    if case_rows:
        (rt, vt), (rp, vp) = _worst(case_rows, "ct_error"), _worst(case_rows, "cp_error")
        ok = all(r.met() for r in case_rows)
        lines += [
            "Heave h0 = 0.02c with a flap (hinge 0.75c, 2°, the phase by which it leads the heave) or with a mode "
            "(q0 = 0.01, 90° ahead of the heave): mean thrust CT = −mean Cd and input power CP "
            "(`analysis.cycle_analysis`: heave, flap and mode power) of the last cycle; errors of the means (%). The "
            "last column splits the theory's CT into the mean suction and the mean pressure thrust.",
            "",
            *d.propulsion_table(case_rows),
            "",
            f"The largest errors are CT {100 * vt:.2f} % ({rt.case}, k = {rt.k:g}) and CP {100 * vp:.2f} % "
            f"({rp.case}, k = {rp.k:g}): {_within(ok)} the target {100 * d.MEAN_TARGET:g} %.",
            "",
            "The LDVM's CT in the same two parts (mean suction Cs and mean chordwise pressure thrust "
            "Cx_p = −Cd − Cs, α = 0), against the theory's; no target, the parts are a diagnosis of the total:",
            "",
            "| case | k | Cs LDVM | Cs theory | error % | Cx_p LDVM | Cx_p theory | error % |",
            "|---|---|---|---|---|---|---|---|",
            *(f"| {r.case} | {r.k:g} | {r.cs:.6f} | {r.cs_theory:.6f} | {100 * d.relative_error(r.cs, r.cs_theory):.2f} | "
              f"{r.cx_pressure:.6f} | {r.ct_pressure_theory:.6f} | "
              f"{100 * d.relative_error(r.cx_pressure, r.ct_pressure_theory):.2f} |" for r in case_rows),
            "",
        ]
    if equiv:
        ok = all(e.met() for e in equiv)
        lines += [
            "Equivalences at k = 1, LDVM against LDVM (first harmonics of the last cycle): a uniform mode φ = 1 with "
            "q = h/c against the heave h (0.01c, 3 cycles; C_Q against Cn at every step, relative to the largest |Cn|); "
            "the flap-shaped mode φ = min(0, 0.75 − x/c) with q = β against the flap (1°, hinge 0.75c, 4 cycles); "
            "φ = (x/c)² as a 41-point spline table against the callable (q0 = 0.01, 3 cycles).",
            "",
            "| equivalence | quantity | relative error | target | met |",
            "|---|---|---|---|---|",
            *(f"| {e.name} | {e.quantity} | {e.error:.2e} | {e.target:.1e} | {'yes' if e.met() else '**no**'} |"
              for e in equiv),
            "",
            f"Every equivalence is {_within(ok)} its target.",
            "",
        ]
    lines += ["![Camber modes and flap against linear theory](deformation_theory.png)", ""]
    return "\n".join(lines)


#: Targets of the LEV-regime sections: high-frequency share of a load's variance, change of an
#: ensemble mean between the largest and smallest dt (or within this many standard errors), and the
#: replica spread of a cycle mean.
LEV_SMOOTH_TARGET = 0.0005
LEV_DT_TARGET, LEV_DT_SE = 0.03, 2.0
LEV_SPREAD_TARGET = 0.02

#: The load-smoothness variants: (label, Scheme fields, n_nodes).
LEV_SMOOTH_SCHEMES = (("default (AB2 for all vortices), 70 nodes", {}, 70),
                      ("default, 140 nodes", {}, 140),
                      ("no flux through the wall near it, 140 nodes", {"near_wall": "no_flux"}, 140),
                      ("Euler for the LEVs, 140 nodes", {"lev_convection": "euler"}, 140),
                      ("LEVs amalgamated (tolerance 1e-4), 70 nodes", {"lev_merge_tolerance": 1e-4}, 70),
                      ("cores spreading (ν_eff 1e-3 Uc), 70 nodes", {"core_spreading": 1e-3}, 70))

#: The regularisation variants at dt 0.015: (label, config overrides).
LEV_REGULARISATIONS = (
    ("default: wake core 0.02c, LEV plate core 0.02c", {}),
    ("wake core 0.03c", {"core_radius": 0.03}),
    ("wake core 0.04c", {"core_radius": 0.04}),
    ("wake core 0.05c", {"core_radius": 0.05}),
    ("wake core 0.1c", {"core_radius": 0.1}),
    ("LEV plate core 0.05c", {"scheme": {"plate_core_lev": 0.05}}),
    ("new LEV a quarter of the way to the last", {"scheme": {"lev_fraction": 0.25}}),
    ("new LEV half of the way to the last", {"scheme": {"lev_fraction": 0.5}}),
    ("Euler for the LEVs, 140 nodes", {"scheme": {"lev_convection": "euler"}, "n_nodes": 140}),
    ("LEVs amalgamated, tolerance 1e-4", {"scheme": {"lev_merge_tolerance": 1e-4}}),
    ("LEVs amalgamated, tolerance 1e-3", {"scheme": {"lev_merge_tolerance": 1e-3}}),
    ("cores spreading, ν_eff 1e-4 Uc", {"scheme": {"core_spreading": 1e-4}}),
    ("cores spreading, ν_eff 1e-3 Uc", {"scheme": {"core_spreading": 1e-3}}),
    ("TEVs swept back over the plate seen through the LEVs' core", {"scheme": {"plate_core_swept_tev": True}}),
)


def _pm(x: float, se: float) -> str:
    return f"{x:.4f} ± {se:.4f}"


def lev_smoothness_section(out: Path, log, dts=(0.015, 0.0075), workers: int = 2) -> str:
    """Step-to-step noise of the loads while LEVs are shed, against dt and LESP_crit.

    Parameters
    ----------
    out : Path
        The report directory (the figure is written there).
    log : callable
        Called with a line of text per batch of runs.
    dts : sequence of float, optional
        The time steps [c/U].
    workers : int, optional
        Processes.

    Returns
    -------
    str
        The section's markdown.
    """
    from .lev import REFERENCE_FLAP, case_label, smoothness

    variants, labels = [], []
    for dt in dts:
        for lc in (0.19, 0.11):
            for label, scheme, n in LEV_SMOOTH_SCHEMES:
                variants.append((dt, lc, scheme, n))
                labels.append((dt, lc, label))
        variants.append((dt, None, {}, 70))
        labels.append((dt, None, "no LEVs"))
    flapped = [(dt, lc, {}, n) for dt in dts for lc in (0.19, 0.11) for n in (70, 140)]
    log(f"LEV smoothness: {len(variants)} runs, and {len(flapped)} with a flap")
    res = smoothness(variants, workers=workers)
    res_flap = smoothness(flapped, workers=workers, flap=REFERENCE_FLAP)
    rows = []
    for (dt, lc, label), r in zip(labels, res):
        ok = all(r[k] <= LEV_SMOOTH_TARGET for k in ("cl", "cd", "cm", "lesp"))
        rows.append(f"| {dt} | {'none' if lc is None else lc} | {label} | "
                    + " | ".join(f"{100 * r[k]:.3f}" for k in ("cl", "cd", "cm", "lesp"))
                    + f" | {'yes' if ok else 'no'} | {r['bursts']} | {r['max_d2_cl']:.2f} |")
    flap_loads = ("cl", "cd", "cm", "ch", "lesp")
    flap_rows = [f"| {dt} | {lc} | {n} | " + " | ".join(f"{100 * r[k]:.3f}" for k in flap_loads)
                 + f" | {'yes' if all(r[k] <= LEV_SMOOTH_TARGET for k in flap_loads) else 'no'} |"
                 for (dt, lc, _, n), r in zip(flapped, res_flap)]
    b0, phase, hinge = REFERENCE_FLAP
    plt = pyplot(style=None)
    fig, axes = plt.subplots(2, 1, figsize=(9, 6), sharex=True)
    for ax, dt in zip(axes, (dts[0], dts[-1])):
        for (d, lc, label), r in zip(labels, res):
            if d == dt and lc == 0.11:
                sel = (r["t"] >= 3.0) & (r["t"] <= 3.5)
                ax.plot(r["t"][sel], r["cl_trace"][sel], lw=0.9, label=label)
        ax.set_ylabel(f"Cl, dt = {dt}")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    axes[-1].set_xlabel("t / T")
    fig.suptitle(f"LESP_crit 0.11: {case_label('reference')}, pivot c/3 (half a cycle)")
    _save_figure(plt, fig, out / "lev_smoothness.png")
    return "\n".join([
        "## LEV shedding: smoothness of the loads",
        "",
        f"{case_label('reference')} (heave basis), pivot c/3, flat plate, 4 cycles. The "
        "share of each load's variance over cycles 2–4 above 10 times the motion frequency "
        "(`ldvm_cosim.analysis.high_frequency_fraction`), in %; target ≤ "
        f"{100 * LEV_SMOOTH_TARGET:.2f} % for every load.",
        "",
        "| dt | LESP_crit | scheme | Cl | Cd | Cm | LESP | target met | bursts in Cl | max abs Δ²Cl |",
        "|---|---|---|---|---|---|---|---|---|---|",
        *rows,
        "",
        "The last two columns count the bursts of step-to-step alternation in Cl over cycles 2–4 "
        "(`ldvm_cosim.analysis.period_two_bursts`: at least six sign alternations of Δ²Cl, each above "
        "0.1) and give the largest |Δ²Cl|. A vortex that the convection field pushes into the plate is "
        "mirrored back and pushed through again, and its height alternates from step to step: with 70 "
        "nodes the chord-resolution noise crosses the same threshold, with 140 the bursts are these. "
        "`Scheme(near_wall=\"no_flux\")` takes the field's flux through the wall off near it; it is "
        "not a remedy: in some of these runs it lowers the count, in others it raises the largest "
        "|Δ²Cl| (docs/formulation.md §12).",
        "",
        f"With a flap hinged at {hinge}c, β = {math.degrees(b0):.0f}° sin(ωt + {math.degrees(phase):.0f}°) "
        "(the phase relative to the heave), the default scheme, the same shares, with the hinge moment Ch:",
        "",
        "| dt | LESP_crit | nodes | Cl | Cd | Cm | Ch | LESP | target met |",
        "|---|---|---|---|---|---|---|---|---|",
        *flap_rows,
        "",
        "Ch is the roughest load: its moment arm weights the aft chord, where the LEVs pass close to the "
        "flap and the TEVs shed in reversed flow are swept back over it (docs/formulation.md §12 measures "
        "both, as ensembles). Without LEVs every share is zero.",
        "",
        "The default scheme convects the LEVs with the two-level (AB2) formula, which the newest LEVs' "
        "step-by-step placement makes noisy; Euler convection of the LEVs (`Scheme(lev_convection=\"euler\")`) "
        "with 140 nodes is smooth in Cl, Cd and LESP, not yet in Cm. It is not the default because its "
        "means converge worse with dt (next section, docs/formulation.md §12). The two regularisations of "
        "the sheet do not remove the noise: amalgamating the LEVs (`Scheme.lev_merge_tolerance`) adds to it, "
        "because each merge moves a vortex near the plate by a jump; spreading cores "
        "(`Scheme.core_spreading`) act on the free vortices' mutual induction, not on the newest LEVs next "
        "to the plate where the noise starts, and leave every load above the target.",
        "",
        "![Cl while LEVs are shed](lev_smoothness.png)",
        "",
    ])


def lev_convergence_section(out: Path, log, dts=(0.015, 0.01, 0.0075, 0.005), replicas: int = 4,
                            cycles: int = 7, workers: int = 2) -> str:
    """Time-step convergence of ensemble-mean CT, CP and η in the heavy-shedding case, with the
    replica spread.

    Parameters
    ----------
    out : Path
        The report directory (the figure is written there).
    log : callable
        Called with a line of text per batch of runs.
    dts : sequence of float, optional
        The time steps [c/U], largest first.
    replicas, cycles : int, optional
        Runs per ensemble and cycles per run (means over cycles 2 to the last).
    workers : int, optional
        Processes.

    Returns
    -------
    str
        The section's markdown.
    """
    from .lev import CASES, case_label, ensemble, observed_order

    log(f"LEV convergence: {len(dts)} time steps x {replicas} replicas")
    ens = ensemble([("heavy", dt, {}) for dt in dts], replicas=replicas, cycles=cycles, workers=workers)
    fine = ens[-1]
    rows = []
    for e in ens:
        cells = []
        for j in range(3):
            d = e.mean[j] / fine.mean[j] - 1
            se = math.hypot(e.stderr[j], fine.stderr[j])
            cells.append(f"{_pm(e.mean[j], e.stderr[j])} ({100 * d:+.1f} %, {abs(e.mean[j] - fine.mean[j]) / se:.1f} SE)"
                         if e is not fine else _pm(e.mean[j], e.stderr[j]))
        rows.append(f"| {e.dt} | " + " | ".join(cells) + f" | {100 * e.spread[0]:.1f} % | {100 * e.spread[1]:.1f} % |")
    coarse = ens[0]
    verdict = []
    for j, name in ((0, "CT"), (1, "CP")):
        d = abs(coarse.mean[j] / fine.mean[j] - 1)
        nse = abs(coarse.mean[j] - fine.mean[j]) / math.hypot(coarse.stderr[j], fine.stderr[j])
        ok = d <= LEV_DT_TARGET or nse <= LEV_DT_SE
        verdict.append(f"{name}: {100 * d:.1f} % ({nse:.1f} SE) between dt {coarse.dt} and {fine.dt}, "
                       f"target {100 * LEV_DT_TARGET:.0f} % or {LEV_DT_SE:.0f} SE: **{'met' if ok else 'not met'}**")
    spread_ok = all(e.spread[j] <= LEV_SPREAD_TARGET for e in ens for j in (0, 1))
    orders = ""
    if len(dts) >= 3:
        parts = []
        for j, name in ((0, "CT"), (1, "CP")):
            p, lim = observed_order([e.dt for e in ens], [e.mean[j] for e in ens])
            parts.append(f"{name}: p = {p:.2f}, limit {lim:.4f}")
        orders = "Observed order of convergence, least-squares fit C∞ + a dt^p: " + "; ".join(parts) + "."
    plt = pyplot(style=None)
    fig, axes = plt.subplots(1, 2, figsize=(9, 3.6))
    for ax, j, name in ((axes[0], 0, "CT"), (axes[1], 1, "CP")):
        x = [e.dt for e in ens]
        ax.errorbar(x, [e.mean[j] for e in ens], yerr=[2 * e.stderr[j] for e in ens], fmt="o-", capsize=3,
                    label="ensemble mean ± 2 SE")
        for e in ens:
            ax.plot([e.dt] * len(e.runs), e.runs[:, j], "k.", ms=3, alpha=0.5)
        _label(ax, "dt [c/U]", name)
    axes[0].legend(fontsize=8)
    lc = CASES["heavy"][4]
    fig.suptitle(f"{case_label('heavy')}, LESP_crit {lc}: {replicas} replicas (dots)")
    _save_figure(plt, fig, out / "lev_convergence.png")
    return "\n".join([
        "## LEV shedding: ensemble means against the time step",
        "",
        f"{case_label('heavy')} (heave basis), pivot c/3, flat plate, LESP_crit {lc}, "
        f"far wake removed beyond 10 c and merged beyond 3 c. Each row is an ensemble of {replicas} runs whose "
        f"pitch amplitude differs by multiples of 1e-9 rad, {cycles} cycles each, means over cycles 2–{cycles}: "
        "the ensemble mean ± its standard error, in brackets the difference from the smallest dt in % and "
        "in standard errors; the spread is the replicas' standard deviation relative to the mean "
        f"(target ≤ {100 * LEV_SPREAD_TARGET:.0f} %: {'met' if spread_ok else 'not met'} in every row).",
        "",
        "| dt | CT | CP | η | spread CT | spread CP |",
        "|---|---|---|---|---|---|",
        *rows,
        "",
        *[f"- {v}." for v in verdict],
        *([f"- {orders}"] if orders else []),
        "",
        "![Ensemble means against dt](lev_convergence.png)",
        "",
    ])


def lev_regularisation_section(out: Path, log, dt: float = 0.015, replicas: int = 4, cycles: int = 7,
                               workers: int = 2) -> str:
    """What the choices that regularise the LEV sheet do to the means and to the replica spread.

    Parameters
    ----------
    out : Path
        The report directory (nothing is written there).
    log : callable
        Called with a line of text per batch of runs.
    dt : float, optional
        The time step [c/U].
    replicas, cycles : int, optional
        Runs per ensemble and cycles per run (means over cycles 2 to the last).
    workers : int, optional
        Processes.

    Returns
    -------
    str
        The section's markdown.
    """
    from .lev import ensemble

    log(f"LEV regularisation: {len(LEV_REGULARISATIONS)} variants x {replicas} replicas")
    ens = ensemble([("heavy", dt, o) for _, o in LEV_REGULARISATIONS], replicas=replicas, cycles=cycles,
                   workers=workers)
    base = ens[0]
    rows = []
    for (label, _), e in zip(LEV_REGULARISATIONS, ens):
        cells = [_pm(e.mean[j], e.stderr[j]) + ("" if e is base else f" ({100 * (e.mean[j] / base.mean[j] - 1):+.1f} %)")
                 for j in range(3)]
        rows.append(f"| {label} | " + " | ".join(cells) + f" | {100 * e.spread[0]:.1f} % | {100 * e.spread[1]:.1f} % |")
    return "\n".join([
        "## LEV shedding: the regularisation of the vortex sheet",
        "",
        f"The case of the previous section at dt {dt}, {replicas} replicas × {cycles} cycles (means over cycles "
        f"2–{cycles}), with one regularising choice changed at a time: the Vatistas core of the wake's "
        "vortex–vortex induction, the core of an LEV's induction on the plate, where a continuing "
        "episode's new LEV is placed (`Scheme.lev_fraction`: a third of the way from the leading edge to "
        "the last LEV by default), the LEVs' convection, the amalgamation of the LEVs "
        "(`Scheme.lev_merge_tolerance`: Spalart's criterion measured from the leading edge, circulation and "
        "its first moment kept), cores that spread with age (`Scheme.core_spreading`: r_c² = r_0² + "
        "4 ν_eff age in the free vortices' mutual induction) and the core through which the plate sees a TEV "
        "that the reversed flow has carried back over it (`Scheme.plate_core_swept_tev`: the LEVs' core, "
        "reached over one core radius upstream of the trailing edge's line). In brackets: the change of the "
        "ensemble mean from the default.",
        "",
        "| variant | CT | CP | η | spread CT | spread CP |",
        "|---|---|---|---|---|---|",
        *rows,
        "",
        "A larger wake core smooths the sheet's roll-up, and the means move with it: the core is part of the "
        "model (it stands for the viscous core of the shed vorticity), not a numerical knob that a converged "
        "answer is independent of; already 0.03c moves CT and CP by about +12 %. In the St 0.45 case of "
        "docs/formulation.md §12 a core of 0.03c halves the replica spread of 6-cycle means (1.0 % against "
        "1.8 % in CT, 8 replicas at dt 0.0075) and moves CP by +10 %, while 0.04c doubles the spread: a "
        "smaller spread bought with a different answer, which no data here can choose over the default. "
        "The default stays at 0.02c, the value of the published LDVM. Neither "
        "amalgamation nor spreading cores is made the default: in the St 0.45 case of docs/formulation.md §12 "
        "both converge worse with dt than the default does, and amalgamation makes the loads noisier "
        "(previous sections). The swept-back TEVs' core leaves the means as they are; it matters below dt "
        "0.0025, where it makes the spikes of single runs rarer and smaller at dt 0.00175 (docs/formulation.md §12).",
        "",
    ])


def lev_spread_section(out: Path, log, dt: float = 0.0075, replicas: int = 8, cycles: tuple[int, int] = (8, 20),
                       first: int = 3, workers: int = 2) -> str:
    """The replica spread in the St 0.45 case, against the standard error one run states for itself.

    A user with one run has only the standard error :func:`ldvm_cosim.analysis.cycle_analysis`
    states from the scatter of that run's cycles. If the replicas' spread is the flow's
    cycle-to-cycle variability (and not a drift that round-off sets off), that stated error matches
    the replicas' standard deviation, and the spread falls as 1/√N with the N cycles averaged: the
    section shows both, at two averaging windows.

    Parameters
    ----------
    out : Path
        The report directory (the figure is written there).
    log : callable
        Called with a line of text per batch of runs.
    dt : float, optional
        The time step [c/U].
    replicas : int, optional
        Runs per ensemble.
    cycles : (int, int), optional
        Cycles per run of the short and the long window (means over cycles ``first`` to the last).
    first : int, optional
        The first cycle of the means (1-based).
    workers : int, optional
        Processes.

    Returns
    -------
    str
        The section's markdown.
    """
    from .lev import CASES, case_label, ensemble_windows

    log(f"LEV spread: {replicas} replicas x {cycles[1]} cycles, means to cycle {cycles[0]} and {cycles[1]}")
    ((short, long_),) = ensemble_windows([("st045", dt, {})], replicas=replicas, lasts=cycles, first=first,
                                         workers=workers)
    n_short, n_long = cycles[0] - first + 1, cycles[1] - first + 1
    names = ("CT", "CP", "η")
    lc = CASES["st045"][4]

    def rel(x, j, e):
        return f"{x:.4f} ({100 * x / abs(e.mean[j]):.1f} %)"

    def held(e, j):
        return int(np.sum(np.abs(e.runs[:, j] - e.mean[j]) <= e.stated[:, j]))

    rows = []
    for e, n in ((short, n_short), (long_, n_long)):
        sd = e.std
        rows += [f"| {n} | ensemble mean ± SE | " + " | ".join(_pm(e.mean[j], e.stderr[j]) for j in range(3)) + " |",
                 f"| {n} | replicas' standard deviation (spread) | " + " | ".join(rel(sd[j], j, e) for j in range(3)) + " |",
                 f"| {n} | one run's stated SE, rms over the runs | "
                 + " | ".join(rel(e.run_stderr[j], j, e) for j in range(3)) + " |",
                 f"| {n} | runs whose mean ± its stated SE holds the ensemble mean | "
                 + " | ".join(f"{held(e, j)} of {len(e.runs)}" for j in range(3)) + " |"]
    ratio = short.std / short.run_stderr
    shrink = long_.spread / short.spread
    spread_ok = all(short.spread[j] <= LEV_SPREAD_TARGET for j in (0, 1))
    plt = pyplot(style=None)
    fig, axes = plt.subplots(1, 3, figsize=(11, 3.4))
    for ax, j in zip(axes, range(3)):
        for e, n, dx, colour in ((short, n_short, -0.15, "C0"), (long_, n_long, 0.15, "C1")):
            k = np.arange(len(e.runs))
            ax.errorbar(k + dx, e.runs[:, j], yerr=e.stated[:, j], fmt="o", ms=3, capsize=2, color=colour,
                        label=f"one run ± its stated SE, {n} cycles")
            ax.axhline(e.mean[j], color=colour, lw=0.8)
        _label(ax, "replica", names[j])
    axes[0].legend(fontsize=7)
    fig.suptitle(f"{case_label('st045')}, LESP_crit {lc}, dt {dt}: the replicas' means and the ensemble means (lines)")
    _save_figure(plt, fig, out / "lev_spread.png")
    return "\n".join([
        "## LEV shedding: the replica spread, and the uncertainty one run states",
        "",
        f"{case_label('st045')} (heave basis), pivot c/3, flat plate, LESP_crit {lc}, far wake managed as above, "
        f"dt {dt}: {replicas} replicas (pitch amplitudes 1e-9 rad apart), means over cycles {first}–{cycles[0]} "
        f"({n_short} cycles) and {first}–{cycles[1]} ({n_long} cycles). A user with one run has only the standard "
        "error that run states for its own means (`cycle_analysis`: the scatter of its cycles, their "
        "correlation taken into account). If the replicas' spread is the flow's cycle-to-cycle variability, "
        "and not a drift that round-off sets off, the stated error matches the replicas' standard deviation, "
        "and the spread falls as 1/√N with the number N of cycles averaged.",
        "",
        "| cycles | | CT | CP | η |",
        "|---|---|---|---|---|",
        *rows,
        "",
        f"- The replicas' standard deviation over one run's stated SE, {n_short} cycles: "
        + ", ".join(f"{names[j]} {ratio[j]:.2f}" for j in range(3)) + ".",
        f"- The spread of {n_long}-cycle means over that of {n_short}-cycle means: "
        + ", ".join(f"{names[j]} {shrink[j]:.2f}" for j in range(3))
        + f" (1/√N predicts {math.sqrt(n_short / n_long):.2f}).",
        f"- Spread of {n_short}-cycle means, target ≤ {100 * LEV_SPREAD_TARGET:.0f} % in CT and CP: "
        f"**{'met' if spread_ok else 'not met'}**.",
        "",
        "![The replicas' means with their stated standard errors](lev_spread.png)",
        "",
    ])


def lev_section(out: Path, log, quick: bool = False, workers: int = 2) -> str:
    """The LEV-regime sections: smoothness, ensemble convergence with dt, the replica spread, regularisation.

    Parameters
    ----------
    out : Path
        The report directory.
    log : callable
        Called with a line of text per batch of runs.
    quick : bool, optional
        Two time steps (0.015, 0.0075) instead of four (0.015, 0.01, 0.0075, 0.005) in the
        convergence section.
    workers : int, optional
        Processes.

    Returns
    -------
    str
        The sections' markdown.
    """
    dts = (0.015, 0.0075) if quick else (0.015, 0.01, 0.0075, 0.005)
    return "\n".join([lev_smoothness_section(out, log, workers=workers),
                       lev_convergence_section(out, log, dts=dts, workers=workers),
                       lev_spread_section(out, log, workers=workers),
                       lev_regularisation_section(out, log, workers=workers)])


# ------------------------------------------------------------------------------------------ gusts
#: The coupled gust case of docs/validation/gust_response.md (a case file of ``ldvm-cosim gust``).
GUST_CASE = Path(__file__).resolve().parents[1] / "cases" / "naca685_gust.toml"

#: The gradient lengths H [chords] of the coupled envelope: quick and full report.
GUST_LENGTHS = {True: (2.5, 10.0), False: (2.5, 5.0, 10.0, 25.0)}

KUSSNER_TARGET = 0.01
SEARS_TARGET = 0.02
COUPLED_TARGET = 0.03


def _sci(x: float) -> str:
    """A small positive number with three significant digits (scientific below 10⁻³)."""
    return f"{x:.3g}" if x >= 1e-3 else f"{x:.2e}"


def kussner_section(out: Path, log, dts=(0.015, 0.0075), s_end: float = 10.0, froms=(2.0, 2.1)) -> str:
    """Küssner: a sharp-edged gust on a fixed flat plate, C_l/(2π w/U) against the exact ψ(s).

    Parameters
    ----------
    out : Path
        The report directory (the figure ``kussner.png`` is written there).
    log : callable
        Called with a line of text per time step.
    dts : sequence of float, optional
        The time steps [c/U].
    s_end : float, optional
        The runs' length, s = 2Ut/c.
    froms : sequence of float, optional
        The first s of each error column (max over every step from there to ``s_end``).

    Returns
    -------
    str
        The section's markdown.
    """
    from ..theory.wagner import kussner
    from .gusts import kussner_run

    plt = pyplot(style=None)
    fig, (ax, ax_err) = plt.subplots(1, 2, figsize=(11, 4.2))
    runs = {}
    for dt in dts:
        log(f"Küssner, dt {dt}")
        runs[dt] = kussner_run(s_end, dt)
    # the exact ψ is costly (a numerical inversion per point): once per distinct s of all the runs
    ss = np.unique(np.round(np.concatenate([[0.0], *(s for s, _ in runs.values())]), 12))
    exact = kussner(ss)
    ax.plot(ss, exact, "k--", lw=1.2, zorder=3, label="Küssner ψ(s) (exact)")
    rows, worst, worst_early = [], {}, {}
    for dt, (s, ratio) in runs.items():
        err = np.abs(ratio - exact[np.searchsorted(ss, np.round(s, 12))])
        worst_early[dt] = float(np.max(err[s < froms[0]]))
        cells = []
        for s0 in froms:
            keep = np.flatnonzero(s >= s0)
            i = keep[np.argmax(err[keep])]
            worst[(dt, s0)] = (float(err[i]), float(s[i]))
            cells.append(f"{_sci(err[i])} (s = {s[i]:.3f}) {'✓' if err[i] <= KUSSNER_TARGET else '✗'}")
        rows.append(f"| {dt:g} | " + " | ".join(cells) + " |")
        ax.plot(s, ratio, lw=1.0, label=f"LDVM, dt = {dt:g}")
        ax_err.semilogy(s, np.maximum(err, 1e-7), lw=0.9, label=f"dt = {dt:g}")
    _label(ax, "s = 2Ut/c", "Cl / (2π w/U)")
    ax.legend()
    ax_err.axhline(KUSSNER_TARGET, color="k", ls="--", lw=0.8, label=f"target {KUSSNER_TARGET:g}")
    for s0 in froms:
        ax_err.axvline(s0, color="0.5", ls=":", lw=0.8)
    ax_err.set_xlabel("s = 2Ut/c")
    ax_err.set_ylabel("|Cl / (2π w/U) − ψ(s)|")
    ax_err.set_ylim(1e-6, 3.0 * max(worst_early.values()))
    ax_err.grid(alpha=0.3, which="both")
    ax_err.legend(fontsize=8)
    fig.suptitle("Sharp-edged gust w/U = 0.001 on a fixed flat plate (s counted from the leading edge)")
    _save_figure(plt, fig, out / "kussner.png")
    s0, s1 = froms[0], froms[-1]
    met = [dt for dt in dts if worst[(dt, s0)][0] <= KUSSNER_TARGET]
    missed = [dt for dt in dts if dt not in met]
    prose = [f"While the front crosses the chord (s < {s0:g}) Cl oscillates from step to step about ψ, by up to "
             + ", ".join(f"{worst_early[dt]:.2f} (dt = {dt:g})" for dt in dts)
             + ": the front, a ramp one step wide, passes between the chord's quadrature points (these errors shrink "
               f"with the node count, docs/validation/gusts.md); the comparison starts at s = {s0:g}."]
    if met:
        prose.append(f"For s ≥ {s0:g} the target {KUSSNER_TARGET:g} is met at dt = "
                     + ", ".join(f"{dt:g} ({_sci(worst[(dt, s0)][0])})" for dt in met) + ".")
    if missed:
        prose.append(f"It is **not met** for s ≥ {s0:g} at dt = "
                     + ", ".join(f"{dt:g} ({_sci(worst[(dt, s0)][0])} at s = {worst[(dt, s0)][1]:.3f})"
                                 for dt in missed)
                     + ": the step in which the gust front leaves the trailing edge (s = 2), where the "
                       "differenced added-mass rates jump (docs/validation/gusts.md).")
    far = max(worst[(dt, s1)][0] for dt in dts)
    prose.append(f"From s ≥ {s1:g} the largest error over the {len(dts)} time steps is {_sci(far)}"
                 + (", within the target at each." if far <= KUSSNER_TARGET else "."))
    return "\n".join([
        "## Küssner: sharp-edged gust on a fixed flat plate",
        "",
        "Flat plate at rest at zero incidence, LEV off, N = 70; the gust w/U = 10⁻³ reaches the leading edge "
        "at s = 0 (the step's `gust` input, `ldvm_cosim.validation.gusts.kussner_run`). Cells: the largest "
        f"|Cl/(2π w/U) − ψ(s)| over every step from s to {s_end:g}, where it occurs, and whether it is within "
        f"the target {KUSSNER_TARGET:g} (✓) or not (✗). ψ is the exact Küssner function.",
        "",
        "| dt | " + " | ".join(f"s ≥ {v:g}" for v in froms) + " |",
        "|---|" + "---|" * len(froms),
        *rows,
        "",
        " ".join(prose),
        "",
        "![Küssner](kussner.png)",
        "",
    ])


def sears_section(out: Path, log, include_k01: bool) -> str:
    """Sears: the first harmonic of C_l for a harmonic gust on a fixed flat plate, k = 0.5, 1, 2 (and 0.1).

    Parameters
    ----------
    out : Path
        The report directory (no figure).
    log : callable
        Called with a line of text per k.
    include_k01 : bool
        Add k = 0.1 (last of 3 cycles at dt = 0.05, as the ``validation`` test).

    Returns
    -------
    str
        The section's markdown.
    """
    from .gusts import sears_error

    cases = [(0.5, 4, 0.015), (1.0, 4, 0.015), (2.0, 4, 0.015)]
    if include_k01:
        cases.insert(0, (0.1, 3, 0.05))
    rows, worst = [], 0.0
    for k, cycles, dt in cases:
        log(f"Sears k = {k}")
        rel, amp, phase = sears_error(k, cycles=cycles, dt=dt)
        worst = max(worst, rel)
        rows.append(f"| {k:g} | {dt:g} | {cycles} | {_pct(rel)} | {100 * amp:+.2f} % | {math.degrees(phase):+.3f}° |")
    ks = ", ".join(f"{c[0]:g}" for c in cases)
    verdict = "within" if worst <= SEARS_TARGET else "**outside**"
    return "\n".join([
        "## Sears: harmonic gust on a fixed flat plate",
        "",
        "Flat plate at rest at zero incidence, LEV off, N = 70; the gust w/U = 10⁻³ sin(ωt) at the **leading "
        "edge** from t = 0 (`ldvm_cosim.validation.gusts.sears_error`). Reference: Sears referred to the leading "
        "edge, Cl = 2π(w₀/U) S(k) e^{−ik} (`ldvm_cosim.theory.sears`). First harmonic of Cl over the last "
        "cycle (fit with a mean and a linear drift); error = |Cl − Cl_ref| / |Cl_ref| of the complex amplitude.",
        "",
        "| k | dt | cycles | error | amplitude | phase |",
        "|---|---|---|---|---|---|",
        *rows,
        "",
        f"The largest error at k = {ks} is {_pct(worst)}, {verdict} the target {100 * SEARS_TARGET:g} %.",
        "",
    ])


def gust_envelope_section(out: Path, log, quick: bool, case: str | Path = GUST_CASE, lengths=None,
                          settle: float = 30.0, curve_points: int | None = None) -> str:
    """The coupled gust response: peak h/b, α and C_l against H, LDVM (explicit master) against linear theory.

    Parameters
    ----------
    out : Path
        The report directory (the figure ``gust_envelope_report.png`` is written there).
    log : callable
        Called with a line of text per gradient length.
    quick : bool
        Two gradient lengths (:data:`GUST_LENGTHS`) instead of four.
    case : str or Path, optional
        The case file (``ldvm-cosim gust`` format, a 1 − cos gust; its amplitude, section, U* and dt
        are used).
    lengths : sequence of float, optional
        The gradient lengths H [chords] instead of :data:`GUST_LENGTHS`.
    settle : float, optional
        The window after each gust has passed the leading edge [c/U].
    curve_points : int, optional
        The gradient lengths of the reference's line in the figure, spaced geometrically between the
        smallest and the largest H (12 when quick, 24 otherwise).

    Returns
    -------
    str
        The section's markdown.
    """
    from ..atmosphere.envelope import QUANTITIES, gust_envelope, linear_envelope, plot_envelope
    from ..commands.gust import parse_gust_case

    case = Path(case)
    c = parse_gust_case(case.read_text(), base=case.parent)
    lengths = list(GUST_LENGTHS[bool(quick)] if lengths is None else lengths)
    amp = c["gust"].amplitude
    if curve_points is None:
        curve_points = 12 if quick else 24
    result = gust_envelope(c["params"], c["speed_index"], lengths, amplitude=amp, settle=settle, dt=c["dt"],
                           master="explicit", log=lambda line: log(f"coupled gust, {line}"))
    log("coupled gust, the linear reference's line")
    curve = linear_envelope(c["params"], c["speed_index"], np.geomspace(min(lengths), max(lengths), curve_points),
                            amplitude=amp, settle=settle)
    plot_envelope(result, out / "gust_envelope_report.png", curve=curve,
                  title=f"Typical section at U* = {c['speed_index']:g}, 1 - cos gust w/U = {amp:g}: "
                        "peak response against H")
    rows = []
    for row in result["rows"]:
        rows.append(f"| {row['length']:g} | " + " | ".join(f"{row[key]['linear']:.5f}" for key, _ in QUANTITIES)
                    + " | " + " | ".join(f"{100 * row[key]['error']:+.2f} %" for key, _ in QUANTITIES) + " |")
    worst = {key: max(abs(row[key]["error"]) for row in result["rows"]) for key, _ in QUANTITIES}
    at = {key: max(result["rows"], key=lambda row: abs(row[key]["error"]))["length"] for key, _ in QUANTITIES}
    motion = max(worst["h_over_b"], worst["alpha_deg"])
    verdict = "within" if motion <= COUPLED_TARGET else "**outside**"
    p = c["params"]
    try:
        case_name = case.resolve().relative_to(GUST_CASE.parents[2])
    except ValueError:
        case_name = case
    return "\n".join([
        "## Coupled gust response: the typical section in a 1 − cos gust",
        "",
        f"The 2-DOF section of `{case_name}` (μ = {p.mu:g}, a = {p.a:g}, x_α = {p.x_alpha:g}, "
        f"r_α² = {p.r_alpha2:g}, ω_h/ω_α = {p.omega_h:g}) at U* = {c['speed_index']:g}, coupled with the LDVM "
        f"(LEV off, dt = {c['dt']:g}) by the explicit master, in a 1 − cos gust of w/U = {amp:g} with gradient "
        f"length H; the window is 2H + {result['settle']:g} c/U from rest. Reference: the linear section with "
        "exact Theodorsen and Sears aerodynamics in the frequency domain (`ldvm_cosim.theory.gust_section`; "
        "docs/validation/gust_response.md). Peaks of |h/b|, |α| [deg], |Cl| in the window: the reference's, "
        "and the LDVM's difference from it.",
        "",
        "| H [c] | reference: peak h/b | peak α [deg] | peak Cl | LDVM − reference: h/b | α | Cl |",
        "|---|" + "---|" * (2 * len(QUANTITIES)),
        *rows,
        "",
        f"At H = {', '.join(f'{h:g}' for h in lengths)} the largest differences are "
        f"{100 * worst['h_over_b']:.2f} % on the plunge (H = {at['h_over_b']:g}), "
        f"{100 * worst['alpha_deg']:.2f} % on the pitch (H = {at['alpha_deg']:g}) and "
        f"{100 * worst['cl']:.2f} % on the lift (H = {at['cl']:g}): the peak plunge and pitch are {verdict} "
        f"the target {100 * COUPLED_TARGET:g} %.",
        "",
        "![Coupled gust envelope](gust_envelope_report.png)",
        "",
    ])


def gust_section(out: Path, log, quick: bool) -> str:
    """The gust sections: Küssner, Sears and the coupled gust envelope.

    Parameters
    ----------
    out : Path
        The report directory (the figures are written there).
    log : callable
        Called with a line of text per run.
    quick : bool
        Skip Sears at k = 0.1 and run the envelope at two gradient lengths instead of four.

    Returns
    -------
    str
        The sections' markdown.
    """
    return "\n".join([kussner_section(out, log), sears_section(out, log, include_k01=not quick),
                       gust_envelope_section(out, log, quick)])


def write_report(out: str | Path = "docs/validation", quick: bool = False, log=print) -> Path:
    """Run every section and write ``out/README.md`` with its figures.

    Parameters
    ----------
    out : str or Path, optional
        The report directory (created if needed).
    quick : bool, optional
        Skip the slow parts (k = 0.1, for Theodorsen and Sears; the node-count column's 140-node runs
        stay; the camber modes, thrust and power against linear theory at k = 1 only; the LEV
        ensembles at two time steps; the coupled gust envelope at two gradient lengths).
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
        deformation_section(out, log, quick=quick),
        lev_section(out, log, quick=quick),
        gust_section(out, log, quick),
    ]
    parts.append(f"_Run time: {time.perf_counter() - t0:.0f} s._\n")
    path = out / "README.md"
    path.write_text("\n".join(parts))
    return path
