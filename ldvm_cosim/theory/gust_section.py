"""Linear gust response of the typical section (plunge h, pitch α): a reference for the coupled LDVM.

Two linear models of the same physics, thin-aerofoil theory with a flat wake, independent of the
LDVM code:

* :func:`state_space_response` — a Wagner–Küssner state space: Wagner's indicial function for the
  motion and Küssner's for the gust, each a sum of exponentials (first-order lags), plus Theodorsen's
  non-circulatory (added-mass) terms; integrated exactly for a piecewise-linear input
  (``scipy.signal.lsim``).
* :func:`frequency_response` — the exact frequency-domain response: Theodorsen's C(k) for the
  motion, Sears' function for the gust, the gust's spectrum by FFT.

**Units and signs.** Non-dimensional aerofoil (c = U = 1, b = c/2): time t in c/U, s = 2Ut/c = Ut/b
semichords travelled, the section's time τ = ω_α t with ω_α = U/(b U*). The gust w(t) [units of U] is
the vertical velocity (positive up) reaching the **leading edge** at t, as for ``AeroSolver.step``'s
``gust``. Outputs in the project's signs: h the heave of the pivot, positive **up**, as h/b; α nose-up
[rad]; Cl positive up over ½ρU²c; Cm about the pivot, nose-up, over ½ρU²c².

**Equations** (Theodorsen's signs inside: q = [h/b down, α], F = [P/(ρU²b) down, M_α/(ρU²b²)], the
operators ``M_a, B_a, K_a, r, q0, q1`` of :func:`~ldvm_cosim.theory.theodorsen.theodorsen_operators`)::

    M q_ττ + C q_τ + K q = (U*²/(πμ)) F
    F = −(M_a q'' + B_a q' + K_a q) + r (φ ∗ dQ + ψ ∗ dw)           (' = d/ds = (1/U*) d/dτ)
    Q = q0·q + q1·q'  (the three-quarter-chord downwash over U)

with M, C, K the section's matrices (:class:`~ldvm_cosim.structure.parameters.SectionParameters`),
φ Wagner's and ψ Küssner's function (``∗ d`` the Duhamel integral over the input's increments) and
r = [−2π, 2π(a + ½)]: the gust lift 2πρUb (ψ ∗ dw) acts at the quarter chord (the centre of pressure
of the Sears lift at every frequency, hence of any gust), so its moment about the pivot is
b(a + ½) times the lift. With φ ≈ 1 − Σ A_i e^{−β_i s} and ψ ≈ 1 − Σ G_j e^{−g_j s},

    dx_i/ds = −β_i x_i + Q,     dy_j/ds = −g_j y_j + w,
    φ ∗ dQ ≈ (1 − ΣA_i) Q + Σ A_i β_i x_i,     ψ ∗ dw ≈ (1 − ΣG_j) w + Σ G_j g_j y_j.

In the frequency domain (e^{iks}, k = ωb/U, Ω = kU*), φ ∗ → C(k) and ψ ∗ → S(k) e^{−ik}: Sears'
function S, referred to mid-chord, times the delay e^{−ik} of the gust from the leading edge to the
mid-chord (Küssner's ψ is the leading-edge-referred indicial function, :func:`~.wagner.kussner`)::

    [−Ω² M + iΩ C + K − (U*²/(πμ)) A(k)] q̂ = (U*²/(πμ)) r S(k) e^{−ik} ŵ,

A(k) Theodorsen's aerodynamic matrix (:func:`~ldvm_cosim.theory.theodorsen.aero_matrix`).

Only the 2-DOF section: the flap's hinge moment under a gust needs the gust's pressure distribution,
which these indicial functions do not give.

References
----------
R. T. Jones, "Operational treatment of the nonuniform-lift theory in airplane dynamics",
NACA Report 667 (1938).

W. R. Sears, "Some aspects of non-stationary airfoil theory and its practical application",
Journal of the Aeronautical Sciences 8 (1941).

R. L. Bisplinghoff, H. Ashley and R. L. Halfman, *Aeroelasticity*, Addison-Wesley (1955), §5-7
(the gust-entry problem and the quarter-chord centre of pressure).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.optimize import least_squares
from scipy.signal import lsim

from ..structure.parameters import SectionParameters
from .theodorsen import theodorsen_function, theodorsen_operators
from .wagner import WAGNER_JONES, exponential_indicial, sears_function

__all__ = [
    "KUSSNER_LE_FIT",
    "WAGNER_FIT",
    "fit_exponential_indicial",
    "AeroLags",
    "aero_lags",
    "prescribed_motion_loads",
    "GustResponse",
    "state_space_response",
    "frequency_response",
]

#: Four exponentials fitted to the exact Küssner function (leading-edge referred, ψ(0) = 0):
#: ψ ≈ 1 − Σ G_j e^{−g_j s}, ((G1, g1), …). By :func:`fit_exponential_indicial` on
#: :func:`~ldvm_cosim.theory.wagner.kussner` at s in [0.05, 300] (130 points); max |error| 0.0093
#: (at small s, where ψ grows like √s), 0.0053 for s ≥ 2. Sears' two-lag ψ is 0.035 off at s ≈ 20.
KUSSNER_LE_FIT = ((0.09093, 0.02572), (0.44254, 0.17943), (0.31900, 0.91244), (0.14753, 13.56214))

#: Four exponentials fitted to the exact Wagner function (φ(0) = ½): φ ≈ 1 − Σ A_i e^{−β_i s}. By
#: :func:`fit_exponential_indicial` on :func:`~ldvm_cosim.theory.wagner.wagner` at the same points;
#: max |error| 0.0009, and its C(k) within 0.2 % of Theodorsen's for k ≤ 2 (Jones': 2.3 % at k = 0.5).
WAGNER_FIT = ((0.02182, 0.00709), (0.11489, 0.05401), (0.26400, 0.19527), (0.09928, 0.64801))

_B = 0.5  # semichord b = c/2 of the non-dimensional aerofoil (c = U = 1)


def fit_exponential_indicial(s, values, rates0, value_at_start: float | None = 0.0):
    """Least-squares fit of 1 − Σ G_j e^{−g_j s} to an indicial function (rates and amplitudes).

    Parameters
    ----------
    s, values : array_like
        Semichords travelled (> 0) and the function there.
    rates0 : sequence of float
        Starting rates g_j (> 0); their number is the number of terms.
    value_at_start : float or None, optional
        Constrain the fit's value at s = 0, Σ G_j = 1 − ``value_at_start`` (0 for Küssner, ½ for
        Wagner); None: free.

    Returns
    -------
    tuple of (float, float)
        ((G1, g1), …) in increasing g.
    """
    s = np.asarray(s, dtype=float)
    values = np.asarray(values, dtype=float)
    n = len(rates0)

    def terms(p):
        rates = np.exp(p[:n])
        amps = p[n:]
        if value_at_start is not None:
            amps = np.append(amps, 1.0 - value_at_start - amps.sum())
        return list(zip(amps, rates, strict=True))

    p0 = np.concatenate([np.log(rates0), np.full(n if value_at_start is None else n - 1, 1.0 / n)])
    fit = least_squares(lambda p: exponential_indicial(s, terms(p)) - values, p0)
    return tuple(sorted(((float(a), float(g)) for a, g in terms(fit.x)), key=lambda t: t[1]))


@dataclass(frozen=True)
class AeroLags:
    """The aerodynamic lag states in s = Ut/b: ``dz/ds = a z + b_q Q + b_w w``, and their output.

    The effective circulatory downwash (over U) is ``c_z @ z + d_q Q + d_w w`` (the module docstring's
    φ ∗ dQ + ψ ∗ dw), z = [x_1 … (Wagner), y_1 … (Küssner)].

    Attributes
    ----------
    a : ndarray, (n, n)
    b_q, b_w, c_z : ndarray, (n,)
    d_q, d_w : float
    """

    a: np.ndarray
    b_q: np.ndarray
    b_w: np.ndarray
    c_z: np.ndarray
    d_q: float
    d_w: float

    @property
    def size(self) -> int:
        """The number of lag states."""
        return self.a.shape[0]


def aero_lags(wagner_terms=WAGNER_JONES, kussner_terms=KUSSNER_LE_FIT) -> AeroLags:
    """The lag states of φ ≈ 1 − Σ A_i e^{−β_i s} (motion) and ψ ≈ 1 − Σ G_j e^{−g_j s} (gust).

    Parameters
    ----------
    wagner_terms : sequence of (float, float), optional
        ((A_i, β_i), …); Jones' by default.
    kussner_terms : sequence of (float, float), optional
        ((G_j, g_j), …); :data:`KUSSNER_LE_FIT` by default.

    Returns
    -------
    AeroLags
    """
    amp_w = np.array([t[0] for t in wagner_terms], dtype=float)
    rate_w = np.array([t[1] for t in wagner_terms], dtype=float)
    amp_g = np.array([t[0] for t in kussner_terms], dtype=float)
    rate_g = np.array([t[1] for t in kussner_terms], dtype=float)
    nw, ng = amp_w.size, amp_g.size
    return AeroLags(a=-np.diag(np.concatenate([rate_w, rate_g])),
                    b_q=np.concatenate([np.ones(nw), np.zeros(ng)]),
                    b_w=np.concatenate([np.zeros(nw), np.ones(ng)]),
                    c_z=np.concatenate([amp_w * rate_w, amp_g * rate_g]),
                    d_q=float(1.0 - amp_w.sum()), d_w=float(1.0 - amp_g.sum()))


def _project_loads(force):
    """Theodorsen's F = [P/(ρU²b), M_α/(ρU²b²)] → (Cl up, Cm about the pivot nose-up)."""
    return -force[0], 0.5 * force[1]


def prescribed_motion_loads(s, alpha, h_over_b_up, w=None, a: float = -0.5, wagner_terms=WAGNER_JONES,
                            kussner_terms=KUSSNER_LE_FIT):
    """Loads of the state-space aerodynamics alone for a prescribed motion and gust, from rest.

    The derivatives of the motion are taken numerically (second-order finite differences), so the
    samples must resolve it.

    Parameters
    ----------
    s : array_like
        Uniform samples of s = Ut/b (semichords), from 0.
    alpha : array_like
        α(s) [rad, nose-up].
    h_over_b_up : array_like
        h/b of the pivot, positive up.
    w : array_like, optional
        The gust at the leading edge over U (positive up); default 0.
    a : float, optional
        The pivot, semichords aft of mid-chord.
    wagner_terms, kussner_terms : optional
        As for :func:`aero_lags`.

    Returns
    -------
    cl, cm : ndarray
        Cl (up, over ½ρU²c) and Cm about the pivot (nose-up, over ½ρU²c²).
    """
    s = np.asarray(s, dtype=float)
    q = np.vstack([-np.asarray(h_over_b_up, dtype=float), np.asarray(alpha, dtype=float)])
    w = np.zeros_like(s) if w is None else np.asarray(w, dtype=float)
    ds = s[1] - s[0]
    qs = np.gradient(q, ds, axis=1, edge_order=2)
    qss = np.gradient(qs, ds, axis=1, edge_order=2)
    ops = theodorsen_operators(a)
    lags = aero_lags(wagner_terms, kussner_terms)
    downwash = ops.q0 @ q + ops.q1 @ qs
    u = np.vstack([downwash, w]).T
    sys = (lags.a, np.column_stack([lags.b_q, lags.b_w]), lags.c_z[None, :], np.array([[lags.d_q, lags.d_w]]))
    _, effective, _ = lsim(sys, u, s)
    force = -(ops.mass @ qss + ops.damping @ qs + ops.stiffness @ q) + np.outer(ops.r, effective)
    return _project_loads(force)


@dataclass(frozen=True)
class GustResponse:
    """A linear gust response in the project's signs (see the module docstring).

    Attributes
    ----------
    t : ndarray
        Time [c/U].
    gust : ndarray
        w/U at the leading edge (positive up).
    h_over_b : ndarray
        Heave of the pivot over b, positive up.
    alpha : ndarray
        Pitch [rad], nose-up.
    cl, cm : ndarray
        Cl (up) and Cm about the pivot (nose-up).
    method : str
        "state-space" or "frequency".
    """

    t: np.ndarray
    gust: np.ndarray
    h_over_b: np.ndarray
    alpha: np.ndarray
    cl: np.ndarray
    cm: np.ndarray
    method: str

    def peaks(self) -> dict:
        """The values of largest magnitude: h/b, α [deg] and Cl, with their times [c/U].

        Returns
        -------
        dict
            ``{"h_over_b_peak": {"value", "t"}, "alpha_deg_peak": ..., "cl_peak": ...}``.
        """
        out = {}
        for key, y in (("h_over_b_peak", self.h_over_b), ("alpha_deg_peak", np.degrees(self.alpha)),
                       ("cl_peak", self.cl)):
            i = int(np.argmax(np.abs(y)))
            out[key] = {"value": float(y[i]), "t": float(self.t[i])}
        return out


def _check(params: SectionParameters, speed_index: float) -> None:
    """``ValueError`` for a section with a flap or a speed index that is not finite and > 0."""
    if params.has_flap:
        raise ValueError("linear gust reference: the section has a flap; only the 2-DOF (h, alpha) section is "
                         "modelled (the gust's hinge moment is not in these indicial functions)")
    if not (math.isfinite(speed_index) and speed_index > 0):
        raise ValueError(f"speed_index = {speed_index!r}: must be finite and > 0")


def _time_grid(duration: float, dt: float) -> np.ndarray:
    """0, dt, … up to ``duration`` [c/U] (``ValueError`` unless both are finite and > 0)."""
    for name, v in (("duration", duration), ("dt", dt)):
        if not (math.isfinite(v) and v > 0):
            raise ValueError(f"{name} = {v!r}: must be finite and > 0")
    return np.arange(int(round(duration / dt)) + 1) * dt


def state_space_response(params: SectionParameters, speed_index: float, gust, duration: float, dt: float = 0.005,
                         wagner_terms=WAGNER_JONES, kussner_terms=KUSSNER_LE_FIT) -> GustResponse:
    """The section's response to ``gust`` from rest, Wagner–Küssner state space (module docstring).

    The state z = [q, q_τ, x, y] in τ = ω_α t; the input w/U is sampled every ``dt`` and taken linear
    in between (``lsim``'s first-order hold), which is exact for that input.

    Parameters
    ----------
    params : SectionParameters
        The 2-DOF section.
    speed_index : float
        U* = U/(bω_α) > 0.
    gust : callable
        ``t -> w/U`` at the leading edge, t in c/U.
    duration, dt : float
        The length and sampling of the response [c/U].
    wagner_terms, kussner_terms : optional
        As for :func:`aero_lags`.

    Returns
    -------
    GustResponse

    Raises
    ------
    ValueError
        For a section with a flap, or a speed index, duration or dt that is not finite and > 0.
    """
    _check(params, speed_index)
    t = _time_grid(duration, dt)
    ops = theodorsen_operators(params.a)
    lags = aero_lags(wagner_terms, kussner_terms)
    n, nl = params.ndof, lags.size
    us = float(speed_index)
    f = us * us / (math.pi * params.mu)
    # structure + added mass; the circulatory force f r (d_q Q + d_w w + c_z z), Q = q0 q + q1 q_τ/U*
    m_eff = params.mass_matrix() + ops.mass / (math.pi * params.mu)
    c_eff = params.damping_matrix() + f / us * ops.damping - f / us * lags.d_q * np.outer(ops.r, ops.q1)
    k_eff = params.stiffness_matrix() + f * ops.stiffness - f * lags.d_q * np.outer(ops.r, ops.q0)
    minv = np.linalg.inv(m_eff)
    size = 2 * n + nl
    a = np.zeros((size, size))
    a[:n, n:2 * n] = np.eye(n)
    a[n:2 * n, :n] = -minv @ k_eff
    a[n:2 * n, n:2 * n] = -minv @ c_eff
    a[n:2 * n, 2 * n:] = f * minv @ np.outer(ops.r, lags.c_z)
    # dz/dτ = U* dz/ds = U* (a_l z + b_q Q + b_w w)
    a[2 * n:, :n] = us * np.outer(lags.b_q, ops.q0)
    a[2 * n:, n:2 * n] = np.outer(lags.b_q, ops.q1)
    a[2 * n:, 2 * n:] = us * lags.a
    bvec = np.zeros(size)
    bvec[n:2 * n] = f * lags.d_w * (minv @ ops.r)
    bvec[2 * n:] = us * lags.b_w
    omega_alpha = 1.0 / (_B * us)
    w = np.array([float(gust(tk)) for tk in t])
    _, _, z = lsim((a, bvec[:, None], np.eye(size), np.zeros((size, 1))), w, omega_alpha * t)
    z = np.atleast_2d(z)
    q, q_tau, lag = z[:, :n].T, z[:, n:2 * n].T, z[:, 2 * n:].T
    q_tautau = a[n:2 * n] @ z.T + np.outer(bvec[n:2 * n], w)
    # F in s-derivatives: q' = q_τ/U*, q'' = q_ττ/U*²
    effective = lags.d_q * (ops.q0 @ q + ops.q1 @ q_tau / us) + lags.c_z @ lag + lags.d_w * w
    force = -(ops.mass @ q_tautau / us**2 + ops.damping @ q_tau / us + ops.stiffness @ q) + np.outer(ops.r, effective)
    cl, cm = _project_loads(force)
    return GustResponse(t, w, -q[0], q[1], cl, cm, "state-space")


def frequency_response(params: SectionParameters, speed_index: float, gust, duration: float, dt: float = 0.005,
                       padding: float = 4000.0) -> GustResponse:
    """The section's response to ``gust`` from rest, exact Theodorsen and Sears (module docstring).

    The gust is sampled every ``dt`` over a window of at least ``padding`` (zeros after its end) and
    transformed by FFT; each frequency is solved for, and the inverse FFT is the response, causal and
    from rest to the extent that the response has died out within the window (the section must be
    below its flutter and divergence speeds).

    Parameters
    ----------
    params : SectionParameters
        The 2-DOF section.
    speed_index : float
        U* = U/(bω_α) > 0.
    gust : callable
        ``t -> w/U`` at the leading edge, t in c/U (0 beyond the window).
    duration, dt : float
        The length and sampling of the response returned [c/U].
    padding : float, optional
        The shortest FFT window [c/U]; it must exceed the gust and the decay of the response.

    Returns
    -------
    GustResponse

    Raises
    ------
    ValueError
        For a section with a flap, or a speed index, duration or dt that is not finite and > 0.
    """
    _check(params, speed_index)
    t_out = _time_grid(duration, dt)
    n_fft = 1 << int(math.ceil(math.log2(max(padding, 2.0 * duration) / dt)))
    t = np.arange(n_fft) * dt
    w = np.array([float(gust(tk)) for tk in t])
    w_hat = np.fft.rfft(w)
    omega = 2.0 * math.pi * np.fft.rfftfreq(n_fft, dt)        # rad per c/U
    k = omega * _B                                             # ωb/U
    k[0] = 1e-9                                                # the steady limit
    us = float(speed_index)
    ops = theodorsen_operators(params.a)
    ck = theodorsen_function(k)
    gust_le = sears_function(k) * np.exp(-1j * k)
    ik = 1j * k
    # A(k) for all k: −((ik)² M_a + ik B_a + K_a) + C(k) r (q0 + ik q1)
    aero = (-(ik[:, None, None] ** 2 * ops.mass + ik[:, None, None] * ops.damping + ops.stiffness)
            + ck[:, None, None] * np.einsum("i,kj->kij", ops.r, ops.q0[None, :] + ik[:, None] * ops.q1[None, :]))
    big_omega = k * us
    f = us * us / (math.pi * params.mu)
    lhs = (-(big_omega ** 2)[:, None, None] * params.mass_matrix() + 1j * big_omega[:, None, None]
           * params.damping_matrix() + params.stiffness_matrix() - f * aero)
    rhs = f * ops.r[None, :] * (gust_le * w_hat)[:, None]
    q_hat = np.linalg.solve(lhs, rhs[..., None])[..., 0]
    force_hat = np.einsum("kij,kj->ki", aero, q_hat) + ops.r[None, :] * (gust_le * w_hat)[:, None]
    q = np.fft.irfft(q_hat, n_fft, axis=0)[: t_out.size].T
    force = np.fft.irfft(force_hat, n_fft, axis=0)[: t_out.size].T
    cl, cm = _project_loads(force)
    return GustResponse(t_out, w[: t_out.size], -q[0], q[1], cl, cm, "frequency")

