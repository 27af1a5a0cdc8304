"""Flutter and limit cycles in the time domain: the LDVM aerofoil coupled with the typical section.

**Time scales.** The aerofoil's time is in c/U (non-dimensional: c = U = 1), the section's natural
unit is 1/ω_α. With b = c/2 and U* = U/(bω_α),

    ω_α = U/(b U*) = 2U/(c U*),        τ = ω_α t = 2 t U/(c U*),

so a mode of frequency Ω = ω/ω_α has the period T = 2π/(Ω ω_α) = π U* c/(Ω U), and at the reduced
frequency k = ωb/U = Ω/U* the period is T = π c/(k U). The NACA-685-type section at its flutter point
(U* = 0.692, k = 1.36) oscillates with T = 2.31 c/U; Lee–Price–Wong's (U* = 6.26, k = 0.084) with
T = 37.6 c/U.

**Aerofoil time step.** The LDVM's error against Theodorsen grows like k·dt (the loads' phase lag;
measured: |ΔCl|/|Cl| ≈ 0.35 k dt, |ΔCm| about twice that, for dt in c/U, at k = 0.08 … 1.4), so
the step is chosen in reduced terms, dt = k_dt / k with k the linear flutter point's reduced
frequency and k_dt = 0.02 by default (about 0.7 % on Cl), and also no longer than the period of the
highest in-vacuo structural mode over ``steps_per_period`` (:func:`suggested_time_step`). The coupling
step is the aerofoil's step (one sub-step per coupled step).

**Growth rate.** A small initial perturbation (α(0) = 0.01 rad by default, LESP off) excites all
modes; after a transient the response is fitted by a sum of damped complex exponentials
(:func:`modal_fit`, the matrix-pencil method on the motion signals h/b, α, β together), and the
growth rate σ (Re λ, in units of ω_α) of the dominant oscillatory mode is the measure of stability;
the logarithmic decrement of the pitch peaks (:func:`log_decrement`) is a cross-check. The flutter
speed is the zero of σ(U*), bracketed around the linear prediction and refined by the Illinois
variant of regula falsi (:func:`find_flutter_speed`).
"""

from __future__ import annotations

import math
import time as _time
from dataclasses import dataclass, field

import numpy as np

from ..aero.config import SolverConfig, WakeManagement
from ..coupling import CouplingDiverged, CouplingHistory, ExplicitStaggered, ImplicitIterative
from ..aero.state import BodyState
from ..structure.parameters import SectionParameters
from ..structure.section import TypicalSection, speed_index_to_omega_alpha

__all__ = [
    "DEFAULT_PERTURBATION",
    "aero_config_for",
    "suggested_time_step",
    "coupled_run",
    "ModalFit",
    "modal_fit",
    "GrowthRate",
    "growth_rate",
    "log_decrement",
    "SpeedEvaluation",
    "TimeDomainFlutter",
    "find_flutter_speed",
    "linear_reference",
    "LimitCycle",
    "limit_cycle",
]

DEFAULT_PERTURBATION = BodyState(alpha=0.01)


# --------------------------------------------------------------------------------------------------
# Set-up
# --------------------------------------------------------------------------------------------------


def aero_config_for(params: SectionParameters, dt: float, lesp_crit: float | None = None,
                    wake: WakeManagement | None = None, **options) -> SolverConfig:
    """The aerofoil configuration of the section: flat plate, pivot (1 + a)/2, hinge (1 + c)/2.

    Parameters
    ----------
    params : SectionParameters
        The section.
    dt : float
        The aerofoil time step [time unit].
    lesp_crit : float, optional
        The critical LESP; None: no LEV shedding.
    wake : WakeManagement, optional
        Far-wake management; default none.
    **options
        Further :class:`SolverConfig` options (not ``pivot`` or ``hinge``).

    Returns
    -------
    SolverConfig
        The configuration.

    Raises
    ------
    ValueError
        If ``pivot`` or ``hinge`` is given: they come from the section's a and c.
    """
    if "pivot" in options or "hinge" in options:
        raise ValueError("aero_config_for: the pivot and hinge come from the section's a and c")
    return SolverConfig(pivot=params.pivot_fraction, hinge=params.hinge_fraction, lesp_crit=lesp_crit, dt=dt,
                        wake=wake or WakeManagement(), **options)


def suggested_time_step(params: SectionParameters, speed_index: float, reduced_frequency: float,
                        k_dt: float = 0.02, steps_per_period: int = 60, dt_max: float = 0.25,
                        chord: float = 1.0, u_ref: float = 1.0) -> float:
    """Aerofoil time step [time unit] for a coupled run at U* (see the module docstring).

    dt = min(k_dt·(c/2)/(k U), T_min/steps_per_period, dt_max·c/U), T_min = π U* c/(Ω_max U) the
    period of the highest in-vacuo mode (Ω_max = ω_max/ω_α).

    Parameters
    ----------
    params : SectionParameters
        The section.
    speed_index : float
        U* = U/(bω_α).
    reduced_frequency : float
        k = ωb/U (> 0), usually the linear flutter point's.
    k_dt : float, optional
        The reduced step k·dt (> 0).
    steps_per_period : int, optional
        Steps per period of the highest in-vacuo mode.
    dt_max : float, optional
        The longest step [c/U].
    chord, u_ref : float, optional
        c [length] and U [length/time].

    Returns
    -------
    float
        dt [time unit].

    Raises
    ------
    ValueError
        If ``reduced_frequency`` or ``k_dt`` is not finite and > 0.
    """
    if not (reduced_frequency > 0 and math.isfinite(reduced_frequency)):
        raise ValueError(f"reduced_frequency = {reduced_frequency!r}: must be > 0")
    if not (k_dt > 0 and math.isfinite(k_dt)):
        raise ValueError(f"k_dt = {k_dt!r}: must be > 0")
    t_unit = chord / u_ref
    omega_max = float(np.max(params.natural_frequencies()))
    t_min = math.pi * speed_index / omega_max * t_unit
    return float(min(k_dt * t_unit / reduced_frequency, t_min / steps_per_period, dt_max * t_unit))


def coupled_run(params: SectionParameters, speed_index: float, *, dt: float, duration: float,
                initial: BodyState = DEFAULT_PERTURBATION, master: str = "implicit", lesp_crit: float | None = None,
                wake: WakeManagement | None = None, springs=None, solver_options: dict | None = None,
                master_options: dict | None = None, aero_wrapper=None, progress: bool = False,
                description: str | None = None, stop_amplitude: float | None = None
                ) -> tuple[CouplingHistory, TypicalSection]:
    """Run the LDVM aerofoil coupled with the section at U* for ``duration`` (aerofoil time units).

    Parameters
    ----------
    params : SectionParameters
        The section.
    speed_index : float
        U* = U/(bω_α).
    dt : float
        The aerofoil (and coupling) step [time unit].
    duration : float
        The run length [time unit], finite and > 0.
    initial : BodyState, optional
        The initial perturbation (α = 0.01 rad by default).
    master : str, optional
        "implicit" (:class:`~ldvm_cosim.coupling.ImplicitIterative`) or "explicit"
        (:class:`~ldvm_cosim.coupling.ExplicitStaggered`).
    lesp_crit : float, optional
        The critical LESP; None: LESP off.
    wake : WakeManagement, optional
        Far-wake management.
    springs : tuple of Spring, optional
        Nonlinear springs per degree of freedom.
    solver_options : dict, optional
        Go to :class:`SolverConfig` (n_nodes, scheme, chord, u_ref, rho, ...).
    master_options : dict, optional
        Options of the master.
    aero_wrapper : callable, optional
        ``aero_wrapper(solver)`` may wrap the reset solver (e.g. a ``Recorder``): the explicit master
        steps through it, the implicit one steps each accepted iterate through it once more
        (``commit_through``), so that it sees accepted steps only; the caller closes it.
    progress : bool, optional
        Show a progress bar.
    description : str, optional
        The progress bar's label.
    stop_amplitude : float, optional
        [rad]: end the run early once |α| exceeds it (an unstable response leaves the
        small-perturbation range).

    Returns
    -------
    hist : CouplingHistory
        The history (``meta``: speed_index, omega_alpha, dt, master, lesp_crit).
    section : TypicalSection
        The section (for ω_α and the scaling).

    Raises
    ------
    ValueError
        On an unknown ``master`` or a ``duration`` that is not finite and > 0.
    CouplingDiverged
        :class:`~ldvm_cosim.coupling.CouplingDiverged` if the run blows up.
    """
    from ..aero.solver import AeroSolver

    if master not in ("implicit", "explicit"):
        raise ValueError(f"master = {master!r}: must be 'implicit' or 'explicit'")
    if not (math.isfinite(duration) and duration > 0):
        raise ValueError(f"duration = {duration!r}: must be finite and > 0")
    config = aero_config_for(params, dt, lesp_crit, wake, **(solver_options or {}))
    solver = AeroSolver(config)
    section = TypicalSection.for_aerofoil(params, config, speed_index, springs=springs)
    solver.reset(initial)
    section.reset(initial)
    cls = ImplicitIterative if master == "implicit" else ExplicitStaggered
    options = dict(master_options or {})
    aero = solver
    if aero_wrapper is not None:
        wrapped = aero_wrapper(solver)
        if cls is ImplicitIterative:
            options["commit_through"] = wrapped    # the wrapper sees only the accepted iterates
        else:
            aero = wrapped
    m = cls(aero, section, reset=False, **options)
    n_steps = max(1, int(round(duration / dt)))
    stop = None
    if stop_amplitude is not None:
        def stop(k, body, loads):
            """Whether |α| exceeds ``stop_amplitude`` (ends the run)."""
            return abs(body.alpha) > stop_amplitude
    hist = m.run(n_steps, dt, progress=progress, description=description, stop=stop)
    hist.meta.update(speed_index=float(speed_index), omega_alpha=section.omega_alpha, dt=float(dt),
                     master=master, lesp_crit=lesp_crit)
    return hist, section


# --------------------------------------------------------------------------------------------------
# Identification of the modes of a free response
# --------------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class ModalFit:
    """Damped exponentials fitted to a free response: y_j(t) ≈ Re Σ_m c_jm e^{λ_m (t − t0)}.

    Attributes
    ----------
    eigenvalues : ndarray of complex
        λ_m in units of ω_α (Re λ: growth rate σ/ω_α, Im λ: frequency ω/ω_α), sorted by decreasing
        energy.
    energy : ndarray
        Each mode's share of the fitted signal over the window.
    fit_error : float
        The relative RMS misfit of the whole model.
    window : tuple of float
        (t0, t1) in time units.
    """

    eigenvalues: np.ndarray
    energy: np.ndarray
    fit_error: float
    window: tuple[float, float]


def _signal_matrix(hist: CouplingHistory, semichord: float, t_from: float, t_to: float | None = None):
    """The motion channels h/b, α (and β if nonzero) of ``hist`` from ``t_from`` to ``t_to``.

    Returns (times, channels × samples).
    """
    t = hist["t"]
    chans = [hist["h"] / semichord, hist["alpha"]]
    if np.any(hist["beta"] != 0.0):
        chans.append(hist["beta"])
    m = (t >= t_from) & (t <= (t[-1] if t_to is None else t_to))
    y = np.array([c[m] for c in chans])
    return t[m], y


def modal_fit(t: np.ndarray, signals: np.ndarray, omega_alpha: float, order: int = 10,
              max_samples: int = 600) -> ModalFit:
    """Matrix-pencil fit (Hua & Sarkar 1990) of uniformly sampled ``signals`` (channels × samples).

    Each channel is scaled by its RMS; the block-Hankel matrix of all channels is truncated to
    ``order`` singular vectors; the shift-invariance of its row space gives z_m = e^{λ_m Δt}. The
    signals are decimated to at most ``max_samples`` samples. The amplitudes follow by least squares
    on the (complex) Vandermonde basis.

    Parameters
    ----------
    t : ndarray
        Sample times [time unit], uniform.
    signals : ndarray, shape (channels, samples)
        The signals.
    omega_alpha : float
        ω_α [rad/time unit], the unit of the eigenvalues returned.
    order : int, optional
        The number of singular vectors kept (at most; fewer if the rank is lower).
    max_samples : int, optional
        Decimate to at most this many samples.

    Returns
    -------
    ModalFit
        The fitted modes.

    Raises
    ------
    ValueError
        With fewer than 4 ``order`` samples (or a shape mismatch).

    References
    ----------
    Y. Hua and T. K. Sarkar, "Matrix pencil method for estimating parameters of exponentially
    damped/undamped sinusoids in noise", IEEE Trans. Acoust., Speech, Signal Process. 38 (1990).
    """
    t = np.asarray(t, dtype=float)
    y = np.atleast_2d(np.asarray(signals, dtype=float))
    if y.shape[1] != t.size or t.size < 4 * order:
        raise ValueError(f"modal_fit: need at least {4 * order} samples, got {t.size}")
    stride = max(1, int(math.ceil(t.size / max_samples)))
    t, y = t[::stride], y[:, ::stride]
    step = float(np.mean(np.diff(t)))
    rms = np.sqrt(np.mean(y**2, axis=1))
    keep = rms > 0
    y = y[keep] / rms[keep, None]
    n = t.size
    pencil = n // 2
    rows = n - pencil
    hankel = np.vstack([np.lib.stride_tricks.sliding_window_view(ch, pencil + 1)[:rows] for ch in y])
    _, s, vh = np.linalg.svd(hankel, full_matrices=False)
    order = min(order, int(np.sum(s > 1e-10 * s[0])))
    v = vh[:order]
    a = v[:, 1:] @ np.linalg.pinv(v[:, :-1])
    z = np.linalg.eigvals(a)
    z = z[np.abs(z) > 0]
    lam = np.log(z.astype(complex)) / step
    # amplitudes by least squares on the (complex) Vandermonde basis
    basis = z[None, :] ** np.arange(n)[:, None]
    coef, *_ = np.linalg.lstsq(basis, y.T.astype(complex), rcond=None)
    fitted = (basis @ coef).real
    err = float(np.sqrt(np.mean((fitted - y.T) ** 2)))
    energy = np.sum(np.abs(coef) ** 2, axis=1) * np.sum(np.abs(basis) ** 2, axis=0)
    energy = energy / energy.sum()
    order_idx = np.argsort(-energy)
    return ModalFit(lam[order_idx] / omega_alpha, energy[order_idx], err, (float(t[0]), float(t[-1])))


def log_decrement(t: np.ndarray, y: np.ndarray, about: float = 0.0) -> tuple[float, float]:
    """Growth rate and angular frequency from the peaks of y(t) − ``about`` (the equilibrium).

    A straight-line fit of ln|peak| against the peak times (maxima and minima, refined by parabolas),
    and the mean spacing of the maxima.

    Parameters
    ----------
    t : ndarray
        Times [time].
    y : ndarray
        The signal.
    about : float, optional
        The equilibrium.

    Returns
    -------
    sigma : float
        Growth rate σ [1/time]; nan with fewer than 3 maxima.
    omega : float
        Angular frequency ω [rad/time]; nan with fewer than 3 maxima.
    """
    t = np.asarray(t, dtype=float)
    y = np.asarray(y, dtype=float) - about
    inner = y[1:-1]
    imax = np.nonzero((inner > y[:-2]) & (inner >= y[2:]) & (inner > 0))[0] + 1
    imin = np.nonzero((inner < y[:-2]) & (inner <= y[2:]) & (inner < 0))[0] + 1
    if imax.size < 3:
        return math.nan, math.nan
    idx = np.sort(np.concatenate([imax, imin]))
    peaks = np.array([_peak(t, y, i) for i in idx])
    sigma = float(np.polyfit(peaks[:, 0], np.log(np.abs(peaks[:, 1])), 1)[0])
    tmax = np.array([_peak(t, y, i)[0] for i in imax])
    omega = 2.0 * math.pi / float(np.mean(np.diff(tmax)))
    return sigma, omega


def _peak(t, y, i):
    """Time and value of the extremum at sample i, refined by the parabola through i − 1, i, i + 1."""
    y0, y1, y2 = y[i - 1], y[i], y[i + 1]
    den = y0 - 2.0 * y1 + y2
    frac = 0.5 * (y0 - y2) / den if den != 0 else 0.0
    return t[i] + frac * (t[i + 1] - t[i]), y1 - 0.25 * (y0 - y2) * frac


@dataclass(frozen=True)
class GrowthRate:
    """Stability of a free response, in units of ω_α.

    Attributes
    ----------
    sigma : float
        Growth rate σ/ω_α of the dominant oscillatory mode (> 0: unstable).
    frequency : float
        Its ω/ω_α.
    damping_ratio : float
        −σ/|λ|.
    log_decrement_sigma, log_decrement_frequency : float
        The pitch-peak cross-check (σ/ω_α, ω/ω_α).
    fit : ModalFit
        The :class:`ModalFit`.
    """

    sigma: float
    frequency: float
    damping_ratio: float
    log_decrement_sigma: float
    log_decrement_frequency: float
    fit: ModalFit


def growth_rate(hist: CouplingHistory, omega_alpha: float, semichord: float = 0.5, skip: float = 0.25,
                order: int = 10, min_energy: float = 0.02) -> GrowthRate:
    """σ/ω_α of the free response ``hist`` after skipping the first ``skip`` fraction of it.

    Among the fitted modes with frequency above 0.05 ω_α and at least ``min_energy`` of the signal,
    the one with the largest growth rate is the dominant (least stable) mode.

    Parameters
    ----------
    hist : CouplingHistory
        The free response.
    omega_alpha : float
        ω_α [rad/time unit].
    semichord : float, optional
        b [length], to scale h.
    skip : float, optional
        The fraction of the run skipped (transient), in [0, 1).
    order : int, optional
        As for :func:`modal_fit`.
    min_energy : float, optional
        The least share of the signal, relative to the most energetic oscillatory mode.

    Returns
    -------
    GrowthRate
        The dominant mode's growth rate, with the log-decrement cross-check.

    Raises
    ------
    ValueError
        If ``skip`` is outside [0, 1).
    RuntimeError
        If no oscillatory mode is found in the response.
    """
    t = hist["t"]
    if not 0 <= skip < 1:
        raise ValueError(f"skip = {skip!r}: must lie in [0, 1)")
    t_from = t[0] + skip * (t[-1] - t[0])
    tw, y = _signal_matrix(hist, semichord, t_from)
    fit = modal_fit(tw, y, omega_alpha, order=order)
    lam = fit.eigenvalues
    osc = (lam.imag > 0.05) & (fit.energy >= min_energy * np.max(fit.energy[lam.imag > 0.05], initial=0.0))
    if not np.any(osc):
        raise RuntimeError("growth_rate: no oscillatory mode found in the response")
    cand = lam[osc]
    best = cand[np.argmax(cand.real)]
    m = t >= t_from
    ld_sigma, ld_omega = log_decrement(t[m], hist["alpha"][m])
    return GrowthRate(sigma=float(best.real), frequency=float(best.imag), damping_ratio=float(-best.real / abs(best)),
                      log_decrement_sigma=ld_sigma / omega_alpha, log_decrement_frequency=ld_omega / omega_alpha,
                      fit=fit)


# --------------------------------------------------------------------------------------------------
# The flutter speed
# --------------------------------------------------------------------------------------------------


def linear_reference(params: SectionParameters):
    """The exact (Theodorsen) flutter point, or Jones' if the exact solver fails.

    Parameters
    ----------
    params : SectionParameters
        The section.

    Returns
    -------
    FlutterResult
        The linear flutter point.

    Raises
    ------
    RuntimeError
        If neither solver finds one, or the section's first instability is static divergence (zero
        frequency): the time-domain search needs an oscillatory instability.
    """
    from .linear import flutter_exact, flutter_jones

    try:
        lin = flutter_exact(params)
    except (ValueError, RuntimeError, ArithmeticError) as exc:
        try:
            lin = flutter_jones(params, u_max=50.0, n_scan=1000)
        except RuntimeError:
            raise RuntimeError(f"no linear flutter point for this section ({exc})") from exc
    if not lin.reduced_frequency > 1e-9:
        raise RuntimeError(f"the section diverges statically at U* = {lin.flutter_speed:.5g} before it flutters; "
                           "the time-domain search needs an oscillatory instability")
    return lin


@dataclass
class SpeedEvaluation:
    """One coupled run: U*, its growth rate, and what it cost.

    Attributes
    ----------
    speed_index : float
        U* = U/(bω_α).
    growth : GrowthRate
        Its growth rate.
    steps : int
        The coupled steps run.
    wall_time : float
        [s].
    mean_iterations : float
        Mean coupling iterations per step.
    history : CouplingHistory, optional
        The run's history, when kept.
    """

    speed_index: float
    growth: GrowthRate
    steps: int
    wall_time: float
    mean_iterations: float
    history: CouplingHistory | None = field(default=None, repr=False)

    def as_dict(self) -> dict:
        """The run as a JSON-ready dict (without the history)."""
        g = self.growth
        return {"speed_index": self.speed_index, "sigma": g.sigma, "frequency_ratio": g.frequency,
                "damping_ratio": g.damping_ratio, "log_decrement_sigma": g.log_decrement_sigma,
                "fit_error": g.fit.fit_error, "steps": self.steps, "wall_time_s": self.wall_time,
                "mean_iterations": self.mean_iterations}


@dataclass
class TimeDomainFlutter:
    """The flutter point found by coupled simulation.

    Attributes
    ----------
    flutter_speed : float
        U*_F = U/(bω_α).
    reduced_frequency : float
        k = ωb/U = (ω/ω_α)/U* at the flutter point (interpolated between the bracketing runs).
    frequency_ratio : float
        ω/ω_α at the flutter point (interpolated likewise).
    evaluations : list of SpeedEvaluation
        Every run (in order).
    linear : FlutterResult
        The exact-Theodorsen prediction (:class:`~ldvm_cosim.flutter.linear.FlutterResult`).
    dt, duration : float
        Step and length of the runs [time unit].
    master : str
        "implicit" or "explicit".
    converged : bool
        Whether the bracket is narrower than the tolerance.
    params : SectionParameters, optional
        The section.
    """

    flutter_speed: float
    reduced_frequency: float
    frequency_ratio: float
    evaluations: list[SpeedEvaluation]
    linear: object
    dt: float
    duration: float
    master: str
    converged: bool
    params: SectionParameters | None = None

    def as_dict(self) -> dict:
        """The result as a JSON-ready dict, with the linear point and the relative difference to it."""
        lin = self.linear
        return {"flutter_speed": self.flutter_speed, "reduced_frequency": self.reduced_frequency,
                "frequency_ratio": self.frequency_ratio, "method": "time-domain", "master": self.master,
                "dt": self.dt, "duration": self.duration, "converged": self.converged,
                "linear": {"flutter_speed": lin.flutter_speed, "reduced_frequency": lin.reduced_frequency,
                           "frequency_ratio": lin.frequency_ratio, "method": lin.method},
                "relative_difference": self.flutter_speed / lin.flutter_speed - 1.0,
                "evaluations": [e.as_dict() for e in self.evaluations]}

    def bracket(self) -> tuple[SpeedEvaluation, SpeedEvaluation] | None:
        """The closest stable and unstable runs.

        Returns
        -------
        tuple of SpeedEvaluation or None
            (highest stable, lowest unstable); None unless there are both.
        """
        stable = [e for e in self.evaluations if e.growth.sigma < 0]
        unstable = [e for e in self.evaluations if e.growth.sigma >= 0]
        if not stable or not unstable:
            return None
        return (max(stable, key=lambda e: e.speed_index), min(unstable, key=lambda e: e.speed_index))


def find_flutter_speed(params: SectionParameters, *, dt: float | None = None, k_dt: float = 0.02,
                       periods: float = 10.0, bracket: tuple[float, float] | None = None,
                       rtol: float = 2e-3, max_runs: int = 10, initial: BodyState = DEFAULT_PERTURBATION,
                       master: str = "implicit", wake: WakeManagement | None = None, springs=None,
                       solver_options: dict | None = None, master_options: dict | None = None,
                       skip: float = 0.25, stop_factor: float | None = 10.0, keep_histories: bool = True,
                       progress: bool = False, log=None) -> TimeDomainFlutter:
    """The flutter speed of the coupled LDVM + section, as the zero of the growth rate σ(U*).

    The linear (exact Theodorsen) flutter point (U*_L, k_L) sets the defaults: the aerofoil step
    ``dt`` (:func:`suggested_time_step` with ``k_dt``, at 1.1 U*_L), the run length (``periods`` of
    the linear flutter period π c/(k_L U)), the same for every run, and the first bracket
    (0.96 U*_L, 1.04 U*_L), widened by 10 % steps until σ changes sign. The bracket is then refined
    by the Illinois method until it is narrower than ``rtol`` U*, or ``max_runs`` runs were made;
    the flutter point is interpolated linearly in σ between the bracketing runs. An unstable run
    ends early when |α| exceeds ``stop_factor`` times the initial perturbation (the fit stays in the
    small-perturbation range).

    Parameters
    ----------
    params : SectionParameters
        The section.
    dt : float, optional
        The aerofoil step [time unit]; default as above.
    k_dt : float, optional
        See ``dt``.
    periods : float, optional
        Run length in linear flutter periods.
    bracket : tuple of float, optional
        The first (low, high) U* pair, 0 < low < high.
    rtol : float, optional
        The relative bracket width to reach.
    max_runs : int, optional
        The most runs.
    initial : BodyState, optional
        The initial perturbation.
    master, wake, springs, solver_options, master_options
        As for :func:`coupled_run`.
    skip : float, optional
        As for :func:`growth_rate`.
    stop_factor : float, optional
        See above; None: never stop early.
    keep_histories : bool, optional
        Keep each run's history in its :class:`SpeedEvaluation`.
    progress : bool, optional
        Progress bars.
    log : callable, optional
        Called with a line of text per run.

    Returns
    -------
    TimeDomainFlutter
        The flutter point and every run.

    Raises
    ------
    ValueError
        On a bad ``bracket``.
    RuntimeError
        If a coupled run fails, or σ does not change sign within ``max_runs`` runs or six widenings.
    """
    lin = linear_reference(params)
    u_lin, k_lin = lin.flutter_speed, lin.reduced_frequency
    if dt is None:
        dt = suggested_time_step(params, 1.1 * u_lin, k_lin, k_dt=k_dt)
    duration = periods * math.pi / k_lin
    semichord = 0.5 * float((solver_options or {}).get("chord", 1.0))
    size = max(abs(initial.alpha), abs(initial.h) / semichord, abs(initial.beta))
    stop_amplitude = None if stop_factor is None or size == 0 else stop_factor * size
    evaluations: list[SpeedEvaluation] = []
    say = log or (lambda msg: None)

    def evaluate(u: float) -> SpeedEvaluation:
        """One coupled run at U* = ``u`` and its growth rate (appended to the evaluations and logged)."""
        t0 = _time.perf_counter()
        try:
            hist, section = coupled_run(params, u, dt=dt, duration=duration, initial=initial, master=master,
                                        wake=wake, springs=springs, solver_options=solver_options,
                                        master_options=master_options, progress=progress,
                                        description=f"U* = {u:.5g}", stop_amplitude=stop_amplitude)
        except CouplingDiverged as exc:
            raise RuntimeError(f"find_flutter_speed: the coupled run at U* = {u:.6g} failed: {exc}") from exc
        g = growth_rate(hist, section.omega_alpha, section.semichord, skip=skip)
        ev = SpeedEvaluation(u, g, len(hist), _time.perf_counter() - t0, hist.mean_iterations,
                             hist if keep_histories else None)
        evaluations.append(ev)
        say(f"U* = {u:.6g}: sigma/omega_alpha = {g.sigma:+.5f}, omega/omega_alpha = {g.frequency:.4f} "
            f"(log decrement {g.log_decrement_sigma:+.5f}), {ev.wall_time:.1f} s")
        return ev

    if bracket is None:
        lo, hi = 0.96 * u_lin, 1.04 * u_lin
    else:
        lo, hi = (float(x) for x in bracket)
        if not (0 < lo < hi):
            raise ValueError(f"bracket = {bracket!r}: needs 0 < low < high")
    e_lo, e_hi = evaluate(lo), evaluate(hi)
    widen = 0
    while e_lo.growth.sigma >= 0 or e_hi.growth.sigma < 0:
        if len(evaluations) >= max_runs or widen >= 6:
            raise RuntimeError(f"find_flutter_speed: no sign change of the growth rate between U* = {lo:.5g} "
                               f"({e_lo.growth.sigma:+.4g}) and {hi:.5g} ({e_hi.growth.sigma:+.4g}); "
                               "give a wider bracket")
        widen += 1
        if e_lo.growth.sigma >= 0:
            e_hi, lo = e_lo, lo / 1.1
            e_lo = evaluate(lo)
        else:
            e_lo, hi = e_hi, hi * 1.1
            e_hi = evaluate(hi)
    # Illinois regula falsi on σ(U*)
    f_lo, f_hi = e_lo.growth.sigma, e_hi.growth.sigma
    side = 0
    while (e_hi.speed_index - e_lo.speed_index) > rtol * e_lo.speed_index and len(evaluations) < max_runs:
        u_lo, u_hi = e_lo.speed_index, e_hi.speed_index
        u = (u_lo * f_hi - u_hi * f_lo) / (f_hi - f_lo)
        # keep the new point away from the ends so that the bracket shrinks from both sides
        margin = 0.1 * (u_hi - u_lo)
        u = min(max(u, u_lo + margin), u_hi - margin)
        e = evaluate(u)
        if e.growth.sigma < 0:
            e_lo, f_lo = e, e.growth.sigma
            if side == -1:
                f_hi *= 0.5
            side = -1
        else:
            e_hi, f_hi = e, e.growth.sigma
            if side == 1:
                f_lo *= 0.5
            side = 1
    converged = (e_hi.speed_index - e_lo.speed_index) <= rtol * e_lo.speed_index
    s_lo, s_hi = e_lo.growth.sigma, e_hi.growth.sigma
    w = s_lo / (s_lo - s_hi) if s_hi != s_lo else 0.5
    u_f = e_lo.speed_index + w * (e_hi.speed_index - e_lo.speed_index)
    omega_f = e_lo.growth.frequency + w * (e_hi.growth.frequency - e_lo.growth.frequency)
    return TimeDomainFlutter(flutter_speed=float(u_f), reduced_frequency=float(omega_f / u_f),
                             frequency_ratio=float(omega_f), evaluations=evaluations, linear=lin, dt=float(dt),
                             duration=float(duration), master=master, converged=bool(converged),
                             params=params)


# --------------------------------------------------------------------------------------------------
# Limit cycles
# --------------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class LimitCycle:
    """The oscillation at the end of a run, over its last ``cycles`` pitch cycles.

    Amplitudes are half the peak-to-peak.

    Attributes
    ----------
    speed_index : float
        U*.
    alpha_amplitude : float
        [rad].
    h_amplitude : float
        [length].
    beta_amplitude : float
        [rad].
    alpha_mean : float
        [rad].
    period : float
        [time unit].
    frequency_ratio : float
        ω/ω_α.
    reduced_frequency : float
        k = ωb/U.
    amplitude_change : float
        The relative change of the pitch amplitude between the two halves of the window (small on a
        settled limit cycle).
    cycles : int
        The number of pitch cycles analysed.
    settled : bool
        When ``amplitude_change`` is below the tolerance given to :func:`limit_cycle`.
    """

    speed_index: float
    alpha_amplitude: float
    h_amplitude: float
    beta_amplitude: float
    alpha_mean: float
    period: float
    frequency_ratio: float
    reduced_frequency: float
    amplitude_change: float
    cycles: int
    settled: bool

    def as_dict(self) -> dict:
        """The limit cycle as a JSON-ready dict, angles in degrees (``*_deg``)."""
        return {"speed_index": self.speed_index, "alpha_amplitude_deg": math.degrees(self.alpha_amplitude),
                "h_amplitude": self.h_amplitude, "beta_amplitude_deg": math.degrees(self.beta_amplitude),
                "alpha_mean_deg": math.degrees(self.alpha_mean), "period": self.period,
                "frequency_ratio": self.frequency_ratio, "reduced_frequency": self.reduced_frequency,
                "amplitude_change": self.amplitude_change, "cycles": self.cycles, "settled": self.settled}


def limit_cycle(hist: CouplingHistory, speed_index: float, chord: float = 1.0, u_ref: float = 1.0,
                cycles: int = 6, tolerance: float = 0.02) -> LimitCycle:
    """Amplitude and frequency of the oscillation over the last ``cycles`` pitch cycles of ``hist``.

    The cycles are delimited by the upward crossings of the pitch through its mean (linear
    interpolation between samples); the mean is taken over those whole cycles.

    Parameters
    ----------
    hist : CouplingHistory
        The run.
    speed_index : float
        U* of the run.
    chord, u_ref : float, optional
        c [length] and U [length/time].
    cycles : int, optional
        The number of pitch cycles analysed.
    tolerance : float, optional
        ``settled`` when |amplitude_change| is below it.

    Returns
    -------
    LimitCycle
        The oscillation.

    Raises
    ------
    RuntimeError
        If the run has fewer than ``cycles`` whole pitch cycles.
    """
    t, a = hist["t"], hist["alpha"]
    window = t >= t[0] + 0.5 * (t[-1] - t[0])
    for _ in range(2):   # the mean over the last half, then over the whole cycles found with it
        mean = float(np.mean(a[window]))
        d = a - mean
        up = np.nonzero((d[:-1] < 0) & (d[1:] >= 0))[0]
        if up.size < cycles + 1:
            raise RuntimeError(f"limit_cycle: only {max(up.size - 1, 0)} whole pitch cycles in the run; "
                               f"need {cycles}")
        tc = t[up] - d[up] * (t[up + 1] - t[up]) / (d[up + 1] - d[up])
        tc = tc[-(cycles + 1):]
        window = (t >= tc[0]) & (t < tc[-1])
    w = window
    period = float(np.mean(np.diff(tc)))

    def amp(y):
        """Half the peak-to-peak of ``y`` over the window."""
        return 0.5 * float(np.max(y[w]) - np.min(y[w]))

    per_cycle = [0.5 * (np.max(a[(t >= t0) & (t <= t1)]) - np.min(a[(t >= t0) & (t <= t1)]))
                 for t0, t1 in zip(tc[:-1], tc[1:], strict=True)]
    k = len(per_cycle) // 2
    first, second = float(np.mean(per_cycle[:k])), float(np.mean(per_cycle[k:]))
    change = (second - first) / second if second > 0 else math.inf
    omega_alpha = speed_index_to_omega_alpha(speed_index, chord, u_ref)
    omega = 2.0 * math.pi / period
    return LimitCycle(speed_index=float(speed_index), alpha_amplitude=amp(a), h_amplitude=amp(hist["h"]),
                      beta_amplitude=amp(hist["beta"]), alpha_mean=mean, period=period,
                      frequency_ratio=omega / omega_alpha, reduced_frequency=omega * 0.5 * chord / u_ref,
                      amplitude_change=float(change), cycles=cycles, settled=bool(abs(change) < tolerance))
