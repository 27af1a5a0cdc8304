"""Mean thrust, input power and propulsive efficiency of an oscillating flat plate (linear theory).

Built on Theodorsen's loads (:mod:`ldvm_cosim.theory.theodorsen`).

Project conventions (docs/formulation.md §1): chord c = 1, U = 1, time in c/U; h positive up [chords];
α nose-up, β trailing-edge down [rad]; the motion x(t) = Re[x̂ e^{iωt}] with k = ωc/(2U), so that
d/dt ↔ 2ik. Power is the power put in by the actuators,

    CP = −(Cl ḣ/U + Cm α̇ c/U + Ch β̇ c/U)        (Cm about the pivot, Ch about the hinge)

over ½ρU³c, thrust CT = −Cd over ½ρU²c, η = mean CT / mean CP.

Notes
-----
The mean of a product of two harmonics is mean(Re[A e^{iωt}] Re[B e^{iωt}]) = ½ Re[A B̄].

References
----------
I. E. Garrick, "Propulsion of a flapping and oscillating airfoil", NACA Report 567 (1936).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .theodorsen import HarmonicLoads, harmonic_loads, theodorsen_function

__all__ = [
    "GarrickPlunge",
    "garrick_plunge",
    "mean_input_power",
    "harmonic_lesp",
    "mean_thrust",
]


@dataclass(frozen=True)
class GarrickPlunge:
    """Garrick's pure-plunge results.

    Parameters
    ----------
    ct : float or ndarray
        Mean thrust coefficient, over ½ρU²c.
    cp : float or ndarray
        Mean input power coefficient, over ½ρU³c.
    eta : float or ndarray
        Propulsive efficiency ct / cp.
    """

    ct: float | np.ndarray
    cp: float | np.ndarray
    eta: float | np.ndarray


def garrick_plunge(k, h0) -> GarrickPlunge:
    """Garrick (1936): flat plate in pure plunge of amplitude ``h0`` at reduced frequency k.

    Parameters
    ----------
    k : float or array_like
        Reduced frequency k = ωc/(2U).
    h0 : float or array_like
        Plunge amplitude [chords]; ``k`` and ``h0`` may be arrays (broadcast).

    Returns
    -------
    GarrickPlunge
        Floats for scalar inputs, arrays otherwise.

    Notes
    -----
    With C(k) = F + iG,

        CT = 4πk²(h0/c)²(F² + G²),  CP = 4πk²(h0/c)² F,  η = (F² + G²)/F.

    CT is the mean thrust over ½ρU²c; for a plate in pure plunge (no incidence) it is all
    leading-edge suction, so it includes the suction by construction (see :func:`mean_thrust`).
    CP is the mean power over ½ρU³c that the plunge actuator supplies. At k = 0 both vanish and η is
    the limit 1.
    """
    k = np.asarray(k, dtype=float)
    h0 = np.asarray(h0, dtype=float)
    ck = theodorsen_function(k)
    F, G = np.real(ck), np.imag(ck)
    scale = 4.0 * math.pi * k**2 * h0**2
    ct = scale * (F**2 + G**2)
    cp = scale * F
    eta = (F**2 + G**2) / F
    if np.ndim(ct) == 0:
        return GarrickPlunge(float(ct), float(cp), float(eta))
    return GarrickPlunge(ct, cp, eta)


def _amplitudes(loads, alpha0, h0, beta0, phase_alpha, phase_h, phase_beta):
    """(cl, cm about the pivot, ch, α̂, ĥ, β̂) from ``loads`` and the amplitudes given.

    From a :class:`HarmonicLoads` its own motion amplitudes are used unless amplitudes are given;
    from a triple, missing amplitudes are 0.
    """
    if isinstance(loads, HarmonicLoads):
        cl, cm, ch = loads.cl, loads.cm_pivot, loads.ch
        alpha = loads.alpha if alpha0 is None else alpha0 * np.exp(1j * phase_alpha)
        h = loads.h if h0 is None else h0 * np.exp(1j * phase_h)
        beta = loads.beta if beta0 is None else beta0 * np.exp(1j * phase_beta)
    else:
        cl, cm, ch = loads
        alpha = (alpha0 or 0.0) * np.exp(1j * phase_alpha)
        h = (h0 or 0.0) * np.exp(1j * phase_h)
        beta = (beta0 or 0.0) * np.exp(1j * phase_beta)
    return cl, cm, ch, alpha, h, beta


def mean_input_power(
    k: float,
    loads,
    alpha0: float | None = None,
    h0: float | None = None,
    beta0: float | None = None,
    phase_alpha: float = 0.0,
    phase_h: float = 0.0,
    phase_beta: float = 0.0,
) -> float:
    """Mean input power coefficient CP = −mean(Cl ḣ/U + Cm α̇ c/U + Ch β̇ c/U) of a harmonic motion.

    Parameters
    ----------
    k : float
        Reduced frequency k = ωc/(2U).
    loads : HarmonicLoads or tuple
        A :class:`~ldvm_cosim.theory.theodorsen.HarmonicLoads` (its moment about the pivot and its
        motion amplitudes are used, unless amplitudes are given here) or a triple of complex
        amplitudes ``(cl, cm_about_pivot, ch)`` (``ch`` may be ``None`` without a flap).
    alpha0, h0, beta0 : float, optional
        Motion amplitudes as in :func:`~ldvm_cosim.theory.theodorsen.harmonic_loads`: α0, β0 [rad];
        h0 [chords], UP positive.
    phase_alpha, phase_h, phase_beta : float, optional
        Their phases [rad].

    Returns
    -------
    float
        CP, over ½ρU³c.

    Raises
    ------
    ValueError
        If there is a flap motion but no hinge moment (``ch`` is None).

    Notes
    -----
    With ḣ/U = Re[2ik ĥ e^{iωt}] (c = U = 1):

        CP = −½ Re[cl·conj(2ik ĥ) + cm·conj(2ik α̂) + ch·conj(2ik β̂)]
    """
    cl, cm, ch, alpha, h, beta = _amplitudes(loads, alpha0, h0, beta0, phase_alpha, phase_h, phase_beta)
    rate = 2j * k
    total = cl * np.conj(rate * h) + cm * np.conj(rate * alpha)
    if ch is not None:
        total = total + ch * np.conj(rate * beta)
    elif beta != 0.0:
        raise ValueError("a flap motion needs the hinge moment: loads.ch is None")
    return float(-0.5 * np.real(total))


def harmonic_lesp(
    k: float,
    alpha0: float = 0.0,
    h0: float = 0.0,
    beta0: float = 0.0,
    phase_alpha: float = 0.0,
    phase_h: float = 0.0,
    phase_beta: float = 0.0,
    pivot: float = 0.25,
    hinge: float | None = None,
) -> complex:
    """Complex amplitude of the leading-edge suction parameter A0 (LESP) in Theodorsen's theory.

    Parameters
    ----------
    k : float
        Reduced frequency k = ωc/(2U).
    alpha0, h0, beta0 : float, optional
        Amplitudes: α0 [rad] nose-up, h0 [chords] up, β0 [rad] trailing-edge down.
    phase_alpha, phase_h, phase_beta : float, optional
        Their phases [rad].
    pivot : float, optional
        x_p/c from the leading edge (default 0.25).
    hinge : float or None, optional
        x_b/c from the leading edge; None: no flap (β0 must be 0).

    Returns
    -------
    complex
        Â0, with the LESP A0(t) = Re[Â0 e^{iωt}].

    Raises
    ------
    ValueError
        If ``beta0`` ≠ 0 without a hinge.

    Notes
    -----
    The bound sheet is the quasi-steady Glauert sheet of the motion's downwash W (docs/formulation.md,
    no wake) plus the sheet induced by the harmonic wake. Kelvin's theorem fixes the wake strength, and
    the wake's contribution to A0 is then −(1 − C(k)) times the quasi-steady A0 + A1/2, so

        A0 = A0_qs − (1 − C(k)) (A0_qs + A1_qs/2)

    where A0_qs = −(1/π)∫W/U dθ and A1_qs = (2/π)∫W/U cos θ dθ are the Glauert coefficients of the
    linearised downwash W/U = −α + ḣ/U − α̇(x − x_p) − [β + β̇(x − x_b)] H(x − x_b) (c = U = 1, rates
    ↔ 2ik). For the rigid plate A0_qs = α − ḣ + α̇(½ − x_p) and A1_qs = α̇/2; the flap terms are
    integrated in closed form over θ ∈ [θ_h, π]. Pure plunge gives A0 = −C(k)ḣ/U, whence Garrick's
    thrust. Arguments as in :func:`~ldvm_cosim.theory.theodorsen.harmonic_loads`.
    """
    alpha = alpha0 * np.exp(1j * phase_alpha)
    h = h0 * np.exp(1j * phase_h)
    beta = beta0 * np.exp(1j * phase_beta)
    rate = 2j * k
    a0 = alpha - rate * h + rate * alpha * (0.5 - pivot)
    a1 = 0.5 * rate * alpha
    if hinge is not None:
        a0_f, a1_f = _flap_glauert(beta, rate * beta, hinge)
        a0 += a0_f
        a1 += a1_f
    elif beta0 != 0.0:
        raise ValueError("beta0 != 0 needs a flap: give hinge (x_b/c)")
    return complex(a0 - (1.0 - theodorsen_function(k)) * (a0 + 0.5 * a1))


def _flap_glauert(beta, beta_dot, hinge):
    """Quasi-steady A0, A1 of the flap downwash W/U = −β − β̇ (x − x_b) aft of the hinge (c = U = 1).

    With x = (1 − cos θ)/2: A0 = −(1/π)∫_{θh}^{π} W dθ, A1 = (2/π)∫_{θh}^{π} W cos θ dθ.
    """
    th = math.acos(1.0 - 2.0 * hinge)
    # ∫ dθ, ∫ x dθ, ∫ cos θ dθ, ∫ x cos θ dθ over [θh, π]
    i0 = math.pi - th
    ic = -math.sin(th)
    icc = 0.5 * (math.pi - th) - 0.25 * math.sin(2.0 * th)
    ix = 0.5 * (i0 - ic)
    ixc = 0.5 * (ic - icc)
    # W = −β − β̇ (x − x_b)
    w0 = -beta * i0 - beta_dot * (ix - hinge * i0)
    w1 = -beta * ic - beta_dot * (ixc - hinge * ic)
    return -w0 / math.pi, 2.0 * w1 / math.pi


def mean_thrust(
    k: float,
    alpha0: float = 0.0,
    h0: float = 0.0,
    phase_alpha: float = 0.0,
    phase_h: float = 0.0,
    pivot: float = 0.25,
) -> float:
    """Mean thrust coefficient of a rigid flat plate in pitch and plunge (Garrick's linear theory).

    Parameters
    ----------
    k : float
        Reduced frequency k = ωc/(2U).
    alpha0, h0 : float, optional
        Amplitudes: α0 [rad] nose-up, h0 [chords] up.
    phase_alpha, phase_h : float, optional
        Their phases [rad].
    pivot : float, optional
        x_p/c from the leading edge (default 0.25).

    Returns
    -------
    float
        Mean CT, over ½ρU²c (positive: thrust).

    Notes
    -----
    Linearised, the drag is Cd = Cn α − Cs (docs/formulation.md), so mean CT = mean(Cs) − mean(Cl α),
    with the leading-edge suction Cs = 2π A0² and A0 from :func:`harmonic_lesp`:

        CT = π |Â0|² − ½ Re[cl·conj(α̂)]

    (Cl for Cn, to first order.) Rigid plate only: the flap's normal force, which the flap's
    drag needs, is not part of Theodorsen's results.
    """
    lesp = harmonic_lesp(k, alpha0, h0, 0.0, phase_alpha, phase_h, 0.0, pivot, None)
    loads = harmonic_loads(k, alpha0, h0, 0.0, phase_alpha, phase_h, 0.0, pivot, None)
    alpha = alpha0 * np.exp(1j * phase_alpha)
    return float(math.pi * abs(lesp) ** 2 - 0.5 * np.real(loads.cl * np.conj(alpha)))
