"""Amplitude scaling of the Anderson et al. (1998) kinematics: the LDVM against linear theory.

The Anderson kinematics (:func:`ldvm_cosim.motion.anderson`, trailing-edge Strouhal basis,
first-harmonic θ0) are scaled at fixed reduced frequency, h0 → s·h0 and θ0 → s·θ0. Linear theory's
CT and CP are quadratic in the amplitudes, so CT/s² and CP/s² of linear theory do not depend on s;
the LDVM's must tend to them as s → 0 and their departure at larger s is the nonlinearity.

The thrust is split as the solver computes it (docs/formulation.md §7.3, flat plate):
CT = mean(−Cn sin α) + mean(Cs cos α), the tilt of the normal force and the leading-edge suction
Cs = 2π A0²; linear theory's split is ½Re∫ΔC_p conj(z_x) dx = −½Re[Cl conj α] and π|a0|²
(:func:`ldvm_cosim.theory.thin_aerofoil.thin_aerofoil_loads`).

The small-angle runs use ``Scheme(small_angle=True)``, a diagnostic of the solver: cos α and sin α
(boundary condition, geometry of the plate and of the shed vortices, projection of the loads) become 1
and α, everything else stays (free wake, V_t = U cos α + ḣ sin α → U + ḣ α in the pressure,
Kelvin, the suction formula). Comparing it with the exact solver separates the kinematic
nonlinearity from the wake's. The frozen-wake runs use ``Scheme(convection="frozen")``, the other
diagnostic: every vortex stays where it was shed, so the wake is the trailing edge's own path,
undeformed, as in linear theory's wake (but not flattened); comparing them with the free wake
measures what the wake's deformation (roll-up) does.

:func:`experiment_errors` runs the LDVM at the experiment's own Strouhal numbers and gives the mean
|relative error| of CT and CP there, beside the same measure for the paper's inviscid model
(interpolated between its points).

Run ``python -m ldvm_cosim.studies.amplitude_scaling --help``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..motion import Harmonic, anderson
from .reference import CASES, AndersonCase, ReferenceData, load_reference

__all__ = ["ScaledRun", "scaled_motion", "run_motion", "linear_point", "scaling_rows",
           "experiment_errors", "table_errors", "with_profile_drag", "reading_error_difference", "scaling_figure", "quasi_steady_a0", "theta_scan", "PIVOT"]

PIVOT = 1.0 / 3.0


@dataclass(frozen=True)
class ScaledRun:
    """Cycle means of one LDVM run, with the thrust split and the suction parameter's first harmonic.

    Attributes
    ----------
    ct, cp : float
        Mean thrust and power over the averaged cycles.
    ct_stderr, cp_stderr : float
        Their standard errors over the cycles (:func:`ldvm_cosim.analysis.cycle_analysis`).
    tilt : float
        mean(−Cn sin α), the normal force's part of CT.
    suction : float
        mean(Cs cos α), the leading-edge suction's part of CT.
    cp_heave, cp_pitch : float
        The heave and pitch parts of CP.
    a0_amp : float
        |first harmonic of A0|, the LESP.
    n_lev : int
        LEVs in the flow at the end.
    cycles : tuple of int
        (first, last) cycles averaged, 1-based.
    """

    ct: float
    cp: float
    ct_stderr: float
    cp_stderr: float
    tilt: float
    suction: float
    cp_heave: float
    cp_pitch: float
    a0_amp: float
    n_lev: int
    cycles: tuple


def scaled_motion(case: AndersonCase, st: float, s: float = 1.0) -> tuple[Harmonic, object]:
    """The case's motion at ``st`` (trailing-edge basis, first-harmonic θ0) with both amplitudes times s.

    Parameters
    ----------
    case : AndersonCase
        The case.
    st : float
        St on the trailing-edge basis of the unscaled motion (fixes ω, hence k).
    s : float, optional
        The amplitude scale.

    Returns
    -------
    motion : Harmonic
        h = s h0 sin ωt, θ = s θ0 sin(ωt + ψ).
    kin : AndersonKinematics
        The unscaled kinematics.
    """
    kin = anderson(case.h0, math.radians(case.alpha0_deg), math.radians(case.psi_deg), st, pivot=PIVOT)
    m = Harmonic(omega=kin.omega, h_amp=s * kin.h0, h_phase=-math.pi / 2,
                 alpha_amp=s * kin.theta0, alpha_phase=kin.psi - math.pi / 2)
    return m, kin


def run_motion(motion: Harmonic, lesp_crit=None, cycles: int = 6, average: int = 4, steps_per_cycle: int = 200,
               max_dt: float = 0.04, linearised: bool = False, frozen_wake: bool = False) -> ScaledRun:
    """Run the LDVM (flat plate, pivot c/3, far wake removed beyond 15 c) and average the last cycles.

    Parameters
    ----------
    motion : Harmonic
        The motion.
    lesp_crit : float or None, optional
        LEV shedding (None: off).
    cycles : int, optional
        Cycles run.
    average : int, optional
        The last ``average`` cycles are averaged.
    steps_per_cycle : int, optional
        Steps per cycle (more where the step would exceed ``max_dt``).
    max_dt : float, optional
        The largest step [c/U], as the Anderson sweeps.
    linearised : bool, optional
        Run with ``Scheme(small_angle=True)`` (cos α = 1, sin α = α).
    frozen_wake : bool, optional
        Run with ``Scheme(convection="frozen")``: the vortices stay where they were shed (LEVs, if
        any, convected by AB2).

    Returns
    -------
    ScaledRun
        The means.
    """
    from ..aero.config import Scheme, SolverConfig
    from ..analysis import cycle_analysis
    from ..simulate import simulate

    T = motion.period
    n = max(steps_per_cycle, math.ceil(T / max_dt))
    diagnostics = {"small_angle": linearised}
    if frozen_wake:  # the LEVs, if any, are convected as by default
        diagnostics.update(convection="frozen", lev_convection=None if lesp_crit is None else "ab2")
    cfg = SolverConfig(pivot=PIVOT, dt=T / n, lesp_crit=lesp_crit, wake={"remove_beyond": 15.0},
                       scheme=Scheme(**diagnostics))
    h = simulate(cfg, motion, n_steps=cycles * n)
    first = cycles - average + 1
    ca = cycle_analysis(h, T, cycles=(first, cycles))
    t = np.asarray(h["t"])
    w = (t > (first - 1) * T + 1e-9) & (t <= cycles * T + 1e-9)
    al = np.asarray(h["alpha"])[w]
    sa, co = (al, 1.0) if linearised else (np.sin(al), np.cos(al))
    a0 = np.asarray(h["lesp"])[w]
    a0_amp = abs(2.0 * np.mean(a0 * np.exp(-1j * motion.omega * t[w])))
    return ScaledRun(ct=ca.ct, cp=ca.cp, ct_stderr=ca.ct_stderr, cp_stderr=ca.cp_stderr,
                     tilt=float(np.mean(-np.asarray(h["cn"])[w] * sa)),
                     suction=float(np.mean(np.asarray(h["cs"])[w] * co)),
                     cp_heave=ca.cp_heave, cp_pitch=ca.cp_pitch, a0_amp=float(a0_amp),
                     n_lev=int(h["n_lev"][-1]), cycles=(first, cycles))


def linear_point(motion: Harmonic) -> dict:
    """Linear thin-aerofoil theory of ``motion``: CT, CP, the thrust split and |a0|.

    Parameters
    ----------
    motion : Harmonic
        A heave and pitch motion (c = U = 1).

    Returns
    -------
    dict
        ``ct``, ``cp``, ``tilt`` (−½Re[Cl conj α]), ``suction`` (π|a0|²), ``a0_amp``.
    """
    from ..theory.thin_aerofoil import HarmonicMotion, thin_aerofoil_loads

    hm = HarmonicMotion(k=motion.omega / 2.0, h=motion.h_amp * np.exp(1j * motion.h_phase),
                        alpha=motion.alpha_amp * np.exp(1j * motion.alpha_phase), pivot=PIVOT)
    L = thin_aerofoil_loads(hm)
    return {"ct": L.ct, "cp": L.cp, "tilt": L.ct_pressure, "suction": L.cs_mean, "a0_amp": abs(L.lesp)}


def quasi_steady_a0(case: AndersonCase, st: float, n: int = 4000) -> dict:
    """The motion's own (quasi-steady) LESP, exact against linearised, over one cycle; no solver.

    A0_qs = sin α − (ḣ/U) cos α + (α̇ c/U)(1/2 − x_p/c) is the solver's A0 of the kinematic downwash
    alone (docs/formulation.md §3, flat plate); linear theory has α − ḣ/U + (α̇ c/U)(1/2 − x_p/c).

    Parameters
    ----------
    case : AndersonCase
        The case.
    st : float
        St (trailing-edge basis).
    n : int, optional
        Samples over the cycle.

    Returns
    -------
    dict
        ``exact``, ``linear``: |first harmonic|; ``ratio`` their ratio; ``mean_square_ratio`` the ratio
        of the means of A0_qs² (the scale of the mean suction 2π mean A0²).
    """
    m, _ = scaled_motion(case, st)
    w = m.omega
    t = np.linspace(0.0, m.period, n, endpoint=False)
    th = m.alpha_amp * np.cos(w * t + m.alpha_phase)
    thd = -m.alpha_amp * w * np.sin(w * t + m.alpha_phase)
    hd = -m.h_amp * w * np.sin(w * t + m.h_phase)
    rot = thd * (0.5 - PIVOT)
    ex = np.sin(th) - hd * np.cos(th) + rot
    li = th - hd + rot

    def first(y):
        return float(abs(2.0 * np.mean(y * np.exp(-1j * w * t))))

    return {"exact": first(ex), "linear": first(li), "ratio": first(ex) / first(li),
            "mean_square_ratio": float(np.mean(ex ** 2) / np.mean(li ** 2))}


def theta_scan(case: AndersonCase, st: float, thetas_deg, **run) -> list[dict]:
    """The LDVM (LEV off) at the case's h0, ω, ψ with other pitch amplitudes θ0; CT, CP, true max AoA.

    Parameters
    ----------
    case : AndersonCase
        The case.
    st : float
        St (trailing-edge basis) that fixes ω.
    thetas_deg : sequence of float
        The pitch amplitudes [deg].
    **run
        Passed to :func:`run_motion`.

    Returns
    -------
    list of dict
        ``theta0_deg``, ``max_aoa_deg`` (the true maximum of θ − arctan(ḣ/U)), ``ct``, ``cp``, ``eta``.
    """
    from ..motion import max_aoa

    m0, kin = scaled_motion(case, st)
    out = []
    for th in thetas_deg:
        m = Harmonic(omega=m0.omega, h_amp=m0.h_amp, h_phase=m0.h_phase, alpha_amp=math.radians(th),
                     alpha_phase=m0.alpha_phase)
        r = run_motion(m, **run)
        out.append({"theta0_deg": th, "max_aoa_deg": math.degrees(max_aoa(case.h0, math.radians(th), kin.psi, kin.omega)),
                    "ct": r.ct, "cp": r.cp, "eta": r.ct / r.cp})
    return out


def scaling_rows(case: AndersonCase, st: float, scales=(0.01, 0.03, 0.1, 0.3, 0.6, 1.0), linearised_at=(1.0,),
                 frozen_at=(), **run) -> list[dict]:
    """CT/s², CP/s², the thrust split over s² and |A0|/s at each scale, with linear theory.

    Parameters
    ----------
    case : AndersonCase
        The case.
    st : float
        The Strouhal number (trailing-edge basis) of the unscaled motion.
    scales : sequence of float, optional
        The scales s.
    linearised_at : sequence of float, optional
        Scales also run with ``Scheme(small_angle=True)``.
    frozen_at : sequence of float, optional
        Scales also run with the frozen wake, ``Scheme(convection="frozen")``.
    **run
        Passed to :func:`run_motion`.

    Returns
    -------
    list of dict
        One per scale (and per diagnostic run): ``s``, ``model`` ("LDVM", "LDVM small-angle" or
        "LDVM frozen wake"),
        ``ct``, ``cp``, ``ct_stderr``, ``cp_stderr``, ``tilt``, ``suction``, ``a0`` (all over s² or
        s), the linear values ``ct_lin`` etc., ``theta0_deg``, ``k``.
    """
    out = []
    jobs = ([(s, "LDVM", {}) for s in scales] + [(s, "LDVM small-angle", {"linearised": True}) for s in linearised_at]
            + [(s, "LDVM frozen wake", {"frozen_wake": True}) for s in frozen_at])
    for s, model, variant in jobs:
        m, kin = scaled_motion(case, st, s)
        r = run_motion(m, **variant, **run)
        L = linear_point(m)
        s2 = s * s
        out.append({"s": s, "model": model, "st": st,
                    "theta0_deg": math.degrees(kin.theta0), "k": kin.omega / 2.0,
                    "ct": r.ct / s2, "cp": r.cp / s2, "ct_stderr": r.ct_stderr / s2, "cp_stderr": r.cp_stderr / s2,
                    "tilt": r.tilt / s2, "suction": r.suction / s2, "a0": r.a0_amp / s,
                    "ct_lin": L["ct"] / s2, "cp_lin": L["cp"] / s2, "tilt_lin": L["tilt"] / s2,
                    "suction_lin": L["suction"] / s2, "a0_lin": L["a0_amp"] / s})
    return out


def experiment_errors(case: AndersonCase, lesp_crit=None, st_max: float = 0.45, ref: ReferenceData | None = None,
                      linearised: bool = False, frozen_wake: bool = False, **run) -> dict:
    """The LDVM at each of the experiment's CT and CP points with St <= ``st_max``; mean |rel. error|.

    Parameters
    ----------
    case : AndersonCase
        The case.
    lesp_crit : float or None, optional
        LEV shedding (None: off).
    st_max : float, optional
        The largest St taken.
    ref : ReferenceData, optional
        The digitisation.
    linearised : bool, optional
        Run with ``Scheme(small_angle=True)`` (cos α = 1, sin α = α).
    frozen_wake : bool, optional
        Run with the frozen wake, ``Scheme(convection="frozen")``.
    **run
        Passed to :func:`run_motion`.

    Returns
    -------
    dict
        ``CT`` and ``CP`` -> list of (St, experiment, LDVM, stderr, inviscid model at St or NaN);
        ``err_CT``, ``err_CP`` (LDVM) and ``inv_CT``, ``inv_CP`` (the paper's inviscid model, over
        the points inside its St range): mean |value/experiment − 1|; ``n_lev`` the largest LEV count.
    """
    ref = ref or load_reference()
    cache = {}
    out = {"n_lev": 0}
    for q, attr in (("CT", "ct"), ("CP", "cp")):
        x, y = ref.curve(case, q, "experiment")
        pts = []
        for st, v in zip(x, y):
            if st > st_max:
                continue
            st = float(st)
            if st not in cache:
                cache[st] = run_motion(scaled_motion(case, st)[0], lesp_crit=lesp_crit, linearised=linearised,
                                       frozen_wake=frozen_wake, **run)
            r = cache[st]
            out["n_lev"] = max(out["n_lev"], r.n_lev)
            pts.append((st, float(v), getattr(r, attr), getattr(r, attr + "_stderr"),
                        ref.at(case, q, "inviscid_numerical", st)))
        out[q] = pts
    out.update(_error_summary(out))
    return out


def _error_summary(pts_by_q: dict) -> dict:
    """Mean |rel. error| of the LDVM (all points; inside the inviscid model's St range) and of the model."""
    out = {}
    for q in ("CT", "CP"):
        pts = pts_by_q[q]
        out[f"err_{q}"] = float(np.mean([abs(p[2] / p[1] - 1.0) for p in pts])) if pts else math.nan
        inside = [p for p in pts if not math.isnan(p[4])]
        out[f"err_{q}_model_range"] = float(np.mean([abs(p[2] / p[1] - 1.0) for p in inside])) if inside else math.nan
        out[f"inv_{q}"] = float(np.mean([abs(p[4] / p[1] - 1.0) for p in inside])) if inside else math.nan
        out[f"n_{q}"], out[f"n_{q}_model_range"] = len(pts), len(inside)
    return out


def table_errors(table, case: AndersonCase, lesp_crit, st_max: float = 0.45, ref: ReferenceData | None = None) -> dict:
    """As :func:`experiment_errors`, from a sweep results table run at the experiment's St.

    Parameters
    ----------
    table : ResultsTable
        Results of ``examples/sweeps/anderson_te_experiment.toml`` (or any table with runs at exactly
        the experiment's St, trailing-edge basis, α0 as the max. angle of attack).
    case : AndersonCase
        The case.
    lesp_crit : float or None
        The LEV setting.
    st_max : float, optional
        The largest St taken.
    ref : ReferenceData, optional
        The digitisation.

    Returns
    -------
    dict
        As :func:`experiment_errors` (the stderr is the table's ``ct_stderr`` / ``cp_stderr``: over
        the replicas for a replicated sweep); ``missing`` counts points without a good run.
    """
    from .anderson import good_runs, runs_of

    ref = ref or load_reference()
    runs = runs_of(good_runs(table)[0], case, "max_aoa", lesp_crit)
    by_st = {round(float(r["motion.strouhal"]), 6): r for r in runs.rows()}
    out = {"n_lev": 0, "missing": 0}
    for q, col in (("CT", "ct"), ("CP", "cp")):
        x, y = ref.curve(case, q, "experiment")
        pts = []
        for st, v in zip(x, y):
            if st > st_max:
                continue
            r = by_st.get(round(float(st), 6))
            if r is None:
                out["missing"] += 1
                continue
            out["n_lev"] = max(out["n_lev"], int(r["n_lev"]))
            pts.append((float(st), float(v), float(r[col]), float(r[col + "_stderr"]),
                        ref.at(case, q, "inviscid_numerical", float(st))))
        out[q] = pts
    out.update(_error_summary(out))
    return out


def _check_drag(cd0: float) -> None:
    """Refuse a section drag coefficient that is not a finite number ≥ 0 (ValueError naming it)."""
    if not (cd0 >= 0.0 and math.isfinite(cd0)):
        raise ValueError(f"cd0 = {cd0!r}: the profile drag coefficient must be a finite number >= 0")


def _check_reading_error(sigma: float) -> None:
    """Refuse a reading error that is not a finite number ≥ 0 (ValueError naming it)."""
    if not (sigma >= 0.0 and math.isfinite(sigma)):
        raise ValueError(f"sigma = {sigma!r}: the reading error must be a finite number >= 0")


def with_profile_drag(errors: dict, cd0: float) -> dict:
    """The errors of :func:`experiment_errors` or :func:`table_errors` with a profile drag subtracted.

    An inviscid model has no skin friction or form drag. The simplest viscous correction, common in
    flapping-foil work, subtracts a constant section drag coefficient from the thrust:
    CT → CT − Cd0 (both on ½ρU²c). The power is unchanged: a streamwise force does no work on a foil
    that moves only across the stream. This is a documented physical choice, not a fit; ``cd0``
    comes from the caller (for the NACA 0012 at the experiment's Re 40 000 see docs/studies).

    Parameters
    ----------
    errors : dict
        As returned by :func:`experiment_errors` (``CT`` and ``CP`` point lists).
    cd0 : float
        Section drag coefficient, ≥ 0.

    Returns
    -------
    dict
        The same keys, the LDVM's CT points shifted by −cd0 and the summary recomputed.
    """
    _check_drag(cd0)
    out = dict(errors)
    out["CT"] = [(st, exp, ldvm - cd0, se, model) for st, exp, ldvm, se, model in errors["CT"]]
    out.update(_error_summary(out))
    return out


def reading_error_difference(errors: dict, sigma: float, quantity: str = "CT", samples: int = 20000,
                             seed: int = 0) -> dict:
    """How sure "the LDVM is no worse than the paper's model" is, given the digitisation's reading error.

    Both the experiment's points and the paper's inviscid-model points were read off the paper's
    figures (``ldvm_cosim/data/README.md``: about ±0.01–0.02 in each value), so the two mean
    |relative errors| that the comparison sets side by side are themselves uncertain, and in a
    correlated way (both divide by the same experiment values). Each sample adds independent normal
    errors of standard deviation ``sigma`` to every experiment value and every model value of the
    points inside the model's St range, and recomputes the LDVM's error minus the model's. The LDVM's
    own values are computed, not read, and carry no reading error; the St of each point is taken as
    read (its error is not modelled).

    Parameters
    ----------
    errors : dict
        As returned by :func:`experiment_errors` or :func:`table_errors` (or :func:`with_profile_drag`).
    sigma : float
        Standard deviation of the reading error, in the quantity's units (≥ 0).
    quantity : str, optional
        ``"CT"`` or ``"CP"``.
    samples : int, optional
        Monte Carlo samples.
    seed : int, optional
        Seed of the generator (numpy's default), so that a table is reproducible.

    Returns
    -------
    dict
        ``difference`` (the LDVM's error minus the model's, as read), ``mean`` and ``sd`` of that
        difference over the samples, ``p_no_worse`` (the fraction of samples where the LDVM's error is
        at most the model's) and ``points``.

    Raises
    ------
    ValueError
        For a negative or non-finite ``sigma``, or fewer than 1 sample.
    """
    _check_reading_error(sigma)
    if samples < 1:
        raise ValueError(f"samples = {samples!r}: must be >= 1")
    inside = [p for p in errors[quantity] if not math.isnan(p[4])]
    exp = np.array([p[1] for p in inside])
    ldvm = np.array([p[2] for p in inside])
    model = np.array([p[4] for p in inside])
    rng = np.random.default_rng(seed)
    e = exp + sigma * rng.standard_normal((samples, exp.size))
    m = model + sigma * rng.standard_normal((samples, exp.size))
    d = np.mean(np.abs(ldvm / e - 1.0), axis=1) - np.mean(np.abs(m / e - 1.0), axis=1)
    return {"difference": float(np.mean(np.abs(ldvm / exp - 1.0)) - np.mean(np.abs(model / exp - 1.0))),
            "mean": float(np.mean(d)), "sd": float(np.std(d)), "p_no_worse": float(np.mean(d <= 0.0)),
            "points": len(inside)}


def scaling_figure(rows_by_st: dict, path):
    """CT/s² and CP/s² (and the thrust split) against s, with linear theory's constant.

    Parameters
    ----------
    rows_by_st : dict
        St -> :func:`scaling_rows` result.
    path : str or Path
        The figure file.

    Returns
    -------
    Path
        The written figure.
    """
    from .plotting import pyplot, save

    plt = pyplot()
    fig, axes = plt.subplots(1, 3, figsize=(13, 3.9))
    colors = ["tab:blue", "tab:red", "tab:green"]
    for (st, rows), col in zip(rows_by_st.items(), colors):
        ld = [r for r in rows if r["model"] == "LDVM"]
        sa = [r for r in rows if r["model"] == "LDVM small-angle"]
        fw = [r for r in rows if r["model"] == "LDVM frozen wake"]
        s = np.array([r["s"] for r in ld])
        for ax, q in zip(axes[:2], ("ct", "cp")):
            ax.errorbar(s, [r[q] for r in ld], yerr=[r[q + "_stderr"] for r in ld], color=col, marker="o",
                        label=f"LDVM, St {st:g}")
            ax.axhline(ld[0][q + "_lin"], color=col, ls="--", lw=0.9, label=f"linear theory, St {st:g}")
            ax.plot([r["s"] for r in sa], [r[q] for r in sa], color=col, marker="*", ms=11, ls="none",
                    label=f"LDVM small-angle, St {st:g}")
            if fw:
                ax.plot([r["s"] for r in fw], [r[q] for r in fw], color=col, marker="x", ms=9, ls=":",
                        label=f"LDVM frozen wake, St {st:g}")
        axes[2].plot(s, [r["suction"] for r in ld], color=col, marker="o", label=f"suction, St {st:g}")
        axes[2].plot(s, [r["tilt"] for r in ld], color=col, marker="s", ls=":", label=f"normal-force tilt, St {st:g}")
        axes[2].axhline(ld[0]["suction_lin"], color=col, ls="--", lw=0.9)
        axes[2].axhline(ld[0]["tilt_lin"], color=col, ls="-.", lw=0.9)
    for ax, title in zip(axes, ("CT / s²", "CP / s²", "CT split / s² (dashed: linear suction, dash-dot: linear tilt)")):
        ax.set_xscale("log")
        ax.set_xlabel("amplitude scale s (h0 → s h0, θ0 → s θ0, k fixed)")
        ax.set_title(title)
    fig.suptitle("Anderson et al. (1998), h0/c = 0.75, α0 = 15°, ψ = 75°, trailing-edge St, first-harmonic θ0: "
                 "LDVM (LEV off) against linear theory", y=1.0)
    handles, labels = axes[0].get_legend_handles_labels()
    h2, l2 = axes[2].get_legend_handles_labels()
    fig.legend(handles + h2, labels + l2, loc="lower center", ncol=5, bbox_to_anchor=(0.5, -0.2), frameon=False)
    fig.tight_layout()
    return save(fig, path)


def _fmt(v, nd=3):
    return "—" if v is None or (isinstance(v, float) and math.isnan(v)) else f"{v:.{nd}f}"


def main(argv=None) -> None:
    """Print the tables; write the figure (see ``--help``)."""
    import argparse

    p = argparse.ArgumentParser(prog="python -m ldvm_cosim.studies.amplitude_scaling", description=__doc__.split("\n")[0])
    p.add_argument("--scaling", action="store_true", help="the amplitude scaling of the 75° case")
    p.add_argument("--st", type=float, nargs="+", default=[0.3, 0.4], help="St of the scaling (trailing-edge basis)")
    p.add_argument("--figure", default="docs/studies/anderson_amplitude_scaling.png")
    p.add_argument("--errors", action="store_true", help="mean |rel. error| against the experiment, St <= 0.45")
    p.add_argument("--lesp", nargs="+", default=["none"], help="LESP_crit values for --errors ('none': LEV off)")
    p.add_argument("--small-angle", action="store_true", help="--errors also under the small-angle diagnostic")
    p.add_argument("--frozen-wake", action="store_true",
                   help="--errors and --scaling also with the frozen wake (the vortices stay where they were shed)")
    p.add_argument("--theta-scan", action="store_true", help="the 75° case at its headline St with other θ0")
    p.add_argument("--table", help="mean |rel. error| from a sweep results table at the experiment's St (--lesp values)")
    p.add_argument("--profile-drag", type=float, nargs="+", default=[], metavar="CD0",
                   help="--errors and --table also with a constant profile drag CD0 subtracted from CT")
    p.add_argument("--reading-error", type=float, nargs="+", default=[], metavar="SIGMA",
                   help="with --table: how sure the LDVM-minus-model error difference is, for reading errors "
                        "of standard deviation SIGMA in the digitised points")
    a = p.parse_args(argv)
    for cd0 in a.profile_drag:  # refused before any run, not after minutes of them
        try:
            _check_drag(cd0)
        except ValueError as e:
            p.error(f"--profile-drag: {e}")
    for sigma in a.reading_error:
        try:
            _check_reading_error(sigma)
        except ValueError as e:
            p.error(f"--reading-error: {e}")
    if a.scaling:
        case = CASES[3]
        by_st = {}
        for st in a.st:
            rows = scaling_rows(case, st, frozen_at=(0.01, 0.3, 0.6, 1.0) if a.frozen_wake else ())
            by_st[st] = rows
            r0 = rows[0]
            print(f"\nSt {st:g}: θ0 = {r0['theta0_deg']:.2f}°, k = {r0['k']:.4f}; linear theory CT/s² = "
                  f"{r0['ct_lin']:.4f}, CP/s² = {r0['cp_lin']:.4f}, suction {r0['suction_lin']:.4f}, "
                  f"tilt {r0['tilt_lin']:.4f}, |a0|/s {r0['a0_lin']:.4f}")
            print("| model | s | CT/s² | ± | CP/s² | ± | CT err | CP err | suction/s² | tilt/s² | |A0|/s |")
            print("|---|---|---|---|---|---|---|---|---|---|---|")
            for r in rows:
                print(f"| {r['model']} | {r['s']:g} | {r['ct']:.4f} | {r['ct_stderr']:.1e} | {r['cp']:.4f} | "
                      f"{r['cp_stderr']:.1e} | {r['ct'] / r['ct_lin'] - 1:+.3f} | {r['cp'] / r['cp_lin'] - 1:+.3f} | "
                      f"{r['suction']:.4f} | {r['tilt']:.4f} | {r['a0']:.4f} |")
        print("figure:", scaling_figure(by_st, a.figure))
        print("\nThe motion's quasi-steady LESP, exact kinematics against linearised (no solver):")
        print("| St | θ0 [deg] | |A0_qs| exact | linear | ratio | mean A0_qs² ratio |")
        print("|---|---|---|---|---|---|")
        for st in sorted({*a.st, case.headline_st}):
            q = quasi_steady_a0(case, st)
            th = math.degrees(scaled_motion(case, st)[1].theta0)
            print(f"| {st:g} | {th:.2f} | {q['exact']:.4f} | {q['linear']:.4f} | {q['ratio']:.3f} | "
                  f"{q['mean_square_ratio']:.3f} |")
    if a.theta_scan:
        case = CASES[3]
        print(f"\nθ0 scan at St {case.headline_st:g} (h0, ω, ψ of the case; LEV off):")
        print("| θ0 [deg] | true max AoA [deg] | CT | CP | η |")
        print("|---|---|---|---|---|")
        th0 = math.degrees(scaled_motion(case, case.headline_st)[1].theta0)
        for r in theta_scan(case, case.headline_st, (round(th0, 2), 34.0, 31.0, 28.0)):
            print(f"| {r['theta0_deg']:g} | {r['max_aoa_deg']:.1f} | {r['ct']:.3f} | {r['cp']:.3f} | {r['eta']:.3f} |")
    if a.errors:
        print(ERROR_HEADER)
        for lc in a.lesp:
            lesp = None if lc == "none" else float(lc)
            variants = [("LDVM", {})]
            if a.small_angle:
                variants.append(("LDVM small-angle", {"linearised": True}))
            if a.frozen_wake:
                variants.append(("LDVM frozen wake", {"frozen_wake": True}))
            for model, variant in variants:
                for case in CASES[1:]:
                    e = experiment_errors(case, lesp, **variant)
                    _print_errors(case, lc, model, e)
                    for cd0 in a.profile_drag:
                        _print_errors(case, lc, f"{model}, CT − {cd0:g}", with_profile_drag(e, cd0))
    if a.table:
        from ..sweep import read_results

        table = read_results(a.table)
        print(ERROR_HEADER)
        errors = {}  # (LESP_crit, case) -> table_errors, for the reading-error table too
        for lc in a.lesp:
            for case in CASES[1:]:
                e = errors[lc, case.name] = table_errors(table, case, None if lc == "none" else float(lc))
                _print_errors(case, lc, "LDVM (replica means)", e)
                for cd0 in a.profile_drag:
                    _print_errors(case, lc, f"LDVM (replica means), CT − {cd0:g}", with_profile_drag(e, cd0))
        if a.reading_error:
            print("\nThe LDVM's error minus the paper's model's (St ≥ 0.1), as read and under reading errors of "
                  "standard deviation σ in the digitised experiment and model points (20 000 samples):")
            print("| case | LESP_crit | CD0 | quantity | difference as read [points of %] | σ | mean ± SD over "
                  "the samples | P(LDVM no worse) |")
            print("|---|---|---|---|---|---|---|---|")
            for lc in a.lesp:
                for case in CASES[1:]:
                    e0 = errors[lc, case.name]
                    for cd0 in (0.0, *a.profile_drag):
                        e = with_profile_drag(e0, cd0) if cd0 else e0
                        for q in ("CT", "CP") if cd0 == 0.0 else ("CT",):  # the drag leaves CP as it is
                            for sigma in a.reading_error:
                                r = reading_error_difference(e, sigma, q)
                                print(f"| {case.h0:g}, {case.alpha0_deg:g}°, {case.psi_deg:g}° | {lc} | {cd0:g} | {q} "
                                      f"| {100 * r['difference']:+.1f} | {sigma:g} | {100 * r['mean']:+.1f} ± "
                                      f"{100 * r['sd']:.1f} | {r['p_no_worse']:.2f} |", flush=True)


ERROR_HEADER = ("\n| case | LESP_crit | model | CT err, all St ≤ 0.45 | CP err, all | CT err, St ≥ 0.1 | CP err, St ≥ 0.1 "
                "| paper's inviscid CT / CP (St ≥ 0.1) | points CT/CP (all; St ≥ 0.1) | LEVs |\n"
                "|---|---|---|---|---|---|---|---|---|---|")


def _print_errors(case, lc, model, e):
    """One row of the error table and the points under it."""
    print(f"| {case.h0:g}, {case.alpha0_deg:g}°, {case.psi_deg:g}° | {lc} | {model} | {e['err_CT']:.3f} | "
          f"{e['err_CP']:.3f} | {e['err_CT_model_range']:.3f} | {e['err_CP_model_range']:.3f} | "
          f"{e['inv_CT']:.3f} / {e['inv_CP']:.3f} | {e['n_CT']}/{e['n_CP']}; {e['n_CT_model_range']}/"
          f"{e['n_CP_model_range']} | {e['n_lev']} |", flush=True)
    for q in ("CT", "CP"):
        print("    " + q + " " + "; ".join(f"St {p[0]:.3f}: exp {p[1]:.4f} LDVM {p[2]:.4f}±{p[3]:.1e}" for p in e[q]),
              flush=True)


if __name__ == "__main__":
    main()
