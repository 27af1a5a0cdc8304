"""Theodorsen's linear theory of the harmonically oscillating flat plate with a trailing-edge flap.

Sources (formulas only):

* T. Theodorsen, "General theory of aerodynamic instability and the mechanism of flutter",
  NACA Report 496 (1935): the lift P, the moment about the elastic axis M_α and the flap hinge moment
  M_β, with the geometric functions T1 … T14 of the hinge position (Garrick's flap terms).
* Steady thin-aerofoil theory (Glauert) for the k → 0 limit, :func:`steady_thin_aerofoil`.

Two sets of conventions meet here.

**Project (docs/formulation.md §1)** — chord c = 1, x/c from the leading edge; pivot x_p/c (pitch axis, where the
heave h is applied); hinge x_b/c; α nose-up [rad]; h heave of the pivot **up** [chords]; β flap
deflection trailing-edge **down** [rad]; Cl up over ½ρU²c; Cm nose-up about a point over ½ρU²c²;
Ch hinge moment about x_b, positive in the +β sense, over ½ρU²c².  Motions and loads are the real
parts of complex amplitudes times e^{iωt}; the reduced frequency is k = ωc/(2U) = ωb/U.

**Theodorsen (NACA 496)** — semichord b = c/2; lengths from mid-chord in semichords: elastic axis
(our pivot) a = 2 x_p/c − 1, hinge c_h = 2 x_b/c − 1; h **down**; α nose-up; β trailing-edge down;
the force P positive **down**; M_α about the elastic axis nose-up; M_β about the hinge in the β sense.

Conversions used throughout (ρ = U = b = 1 inside the aerodynamic operators, time in b/U, so that a
prime is d/ds with s = Ut/b and d/ds ↔ ik):

    h_Theodorsen / b = −2 h / c          (down vs up, semichords vs chords)
    Cl       = −P   / (ρU²b)             (½ρU²c = ρU²b)
    Cm_pivot =  M_α / (2ρU²b²)           (½ρU²c² = 2ρU²b²)
    Ch       =  M_β / (2ρU²b²)

and a moment about another point x_m/c follows from Cm_m = Cm_pivot + Cl (x_m − x_p)/c.

In Theodorsen's operator form, with q = [h/b, α, β] (Theodorsen signs) and
F = [P/(ρU²b), M_α/(ρU²b²), M_β/(ρU²b²)]:

    F = −(M q'' + B q' + K q) + r · C(k) · (Q0·q + Q1·q')

The first group is Theodorsen's "non-circulatory" part (it contains the apparent mass and, for the
flap, some quasi-steady camber terms that Theodorsen books there); the second is the circulatory part,
the only one lagged by C(k).  Q = Q0·q + Q1·q' is the downwash at the three-quarter chord in
Theodorsen's generalised sense (Q/U = α + h' + (½ − a)α' + T10 β/π + T11 β'/(2π)), and
r = [−2π, 2π(a + ½), −T12].

References
----------
T. Theodorsen, "General theory of aerodynamic instability and the mechanism of flutter",
NACA Report 496 (1935).

H. Glauert, *The Elements of Aerofoil and Airscrew Theory*, Cambridge University Press (1926).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.special import hankel2

__all__ = [
    "theodorsen_function",
    "TFunctions",
    "t_functions",
    "AeroOperators",
    "theodorsen_operators",
    "aero_matrix",
    "HarmonicLoads",
    "harmonic_loads",
    "SteadyLoads",
    "steady_thin_aerofoil",
    "pivot_to_a",
    "hinge_to_c",
]


# --------------------------------------------------------------------------------------------------
# Theodorsen's function
# --------------------------------------------------------------------------------------------------


def theodorsen_function(k):
    """Theodorsen's lift-deficiency function C(k) = F + iG.

    Parameters
    ----------
    k : float or array_like
        Reduced frequency k = ωb/U (b the semichord); negative k allowed.

    Returns
    -------
    complex or ndarray of complex
        C(k), a complex scalar or an array of the shape of ``k``.

    Notes
    -----
    C(k) = H1⁽²⁾(k) / (H1⁽²⁾(k) + i H0⁽²⁾(k)), Hankel functions of the second kind.
    C(0) = 1 (steady limit); C(−k) = conj(C(k)) extends it to negative k.
    """
    k_arr = np.asarray(k, dtype=float)
    kk = np.abs(k_arr)
    out = np.ones(kk.shape, dtype=complex)
    pos = kk > 0.0
    if np.any(pos):
        kp = kk[pos]
        h1 = hankel2(1, kp)
        h0 = hankel2(0, kp)
        out[pos] = h1 / (h1 + 1j * h0)
    out = np.where(k_arr < 0.0, np.conj(out), out)
    if out.ndim == 0:
        return complex(out)
    return out


# --------------------------------------------------------------------------------------------------
# Geometry: Theodorsen's T-functions
# --------------------------------------------------------------------------------------------------


def pivot_to_a(pivot: float) -> float:
    """Pivot x_p/c (from the leading edge) → Theodorsen's a (semichords aft of mid-chord).

    Parameters
    ----------
    pivot : float
        x_p/c.

    Returns
    -------
    float
        a = 2 x_p/c − 1.
    """
    return 2.0 * pivot - 1.0


def hinge_to_c(hinge: float) -> float:
    """Hinge x_b/c (from the leading edge) → Theodorsen's c (semichords aft of mid-chord).

    Parameters
    ----------
    hinge : float
        x_b/c.

    Returns
    -------
    float
        c = 2 x_b/c − 1.
    """
    return 2.0 * hinge - 1.0


@dataclass(frozen=True)
class TFunctions:
    """Theodorsen's T1 … T14 for hinge c and elastic axis a (both semichords from mid-chord).

    Parameters
    ----------
    a : float
        Elastic axis, semichords aft of mid-chord.
    c : float
        Hinge, semichords aft of mid-chord.
    T1, T2, T3, T4, T5, T6, T7, T8, T9, T10, T11, T12, T13, T14 : float
        The T-functions (below).

    Notes
    -----
    T1 … T8, T10 … T12 depend on c only; T9, T13, T14 also on a. Definitions (NACA Report 496),
    with φ = arccos c and s = √(1 − c²):

        T1  = −s(2 + c²)/3 + cφ
        T2  = c(1 − c²) − s(1 + c²)φ + cφ²
        T3  = −(1/8 + c²)φ² + cs(7 + 2c²)φ/4 − (1 − c²)(5c² + 4)/8
        T4  = −φ + cs
        T5  = −(1 − c²) − φ² + 2csφ
        T6  = T2
        T7  = −(1/8 + c²)φ + cs(7 + 2c²)/8
        T8  = −s(2c² + 1)/3 + cφ
        T9  = (s³/3 + aT4)/2
        T10 = s + φ
        T11 = φ(1 − 2c) + s(2 − c)
        T12 = s(2 + c) − φ(2c + 1)
        T13 = (−T7 − (c − a)T1)/2
        T14 = 1/16 + ac/2
    """

    a: float
    c: float
    T1: float
    T2: float
    T3: float
    T4: float
    T5: float
    T6: float
    T7: float
    T8: float
    T9: float
    T10: float
    T11: float
    T12: float
    T13: float
    T14: float


def t_functions(c: float, a: float) -> TFunctions:
    """Theodorsen's T-functions for hinge ``c`` and elastic axis ``a``.

    Parameters
    ----------
    c : float
        Hinge, semichords from mid-chord; must lie in [−1, 1] (c = 1: a flap of zero chord, all flap
        terms vanish).
    a : float
        Elastic axis, semichords from mid-chord.

    Returns
    -------
    TFunctions

    Raises
    ------
    ValueError
        If ``c`` is outside [−1, 1].
    """
    if not (-1.0 <= c <= 1.0):
        raise ValueError(f"hinge c = {c!r} semichords: must lie in [-1, 1]")
    phi = math.acos(c)
    s = math.sqrt(max(0.0, 1.0 - c * c))
    T1 = -s * (2.0 + c * c) / 3.0 + c * phi
    T2 = c * (1.0 - c * c) - s * (1.0 + c * c) * phi + c * phi * phi
    T3 = (
        -(0.125 + c * c) * phi * phi
        + 0.25 * c * s * (7.0 + 2.0 * c * c) * phi
        - 0.125 * (1.0 - c * c) * (5.0 * c * c + 4.0)
    )
    T4 = -phi + c * s
    T5 = -(1.0 - c * c) - phi * phi + 2.0 * c * s * phi
    T6 = T2
    T7 = -(0.125 + c * c) * phi + 0.125 * c * s * (7.0 + 2.0 * c * c)
    T8 = -s * (2.0 * c * c + 1.0) / 3.0 + c * phi
    T9 = 0.5 * (s**3 / 3.0 + a * T4)
    T10 = s + phi
    T11 = phi * (1.0 - 2.0 * c) + s * (2.0 - c)
    T12 = s * (2.0 + c) - phi * (2.0 * c + 1.0)
    T13 = 0.5 * (-T7 - (c - a) * T1)
    T14 = 1.0 / 16.0 + 0.5 * a * c
    return TFunctions(a, c, T1, T2, T3, T4, T5, T6, T7, T8, T9, T10, T11, T12, T13, T14)


# --------------------------------------------------------------------------------------------------
# Aerodynamic operators (shared by the harmonic loads and the flutter solvers)
# --------------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class AeroOperators:
    """Theodorsen's aerodynamic operators in his own signs, ρ = U = b = 1, time s = Ut/b.

    Degrees of freedom q = [h/b (down), α (nose-up), β (TE down)] — the first two only when there is
    no flap. Generalised forces F = [P/(ρU²b) (down), M_α/(ρU²b²), M_β/(ρU²b²)]:

        F = −(mass @ q'' + damping @ q' + stiffness @ q) + r · C · (q0 @ q + q1 @ q')

    Parameters
    ----------
    a : float
        Elastic axis, semichords aft of mid-chord.
    c : float or None
        Hinge, semichords aft of mid-chord (None: no flap).
    mass : ndarray, (ndof, ndof)
        Apparent mass (symmetric).
    damping, stiffness : ndarray, (ndof, ndof)
        The non-circulatory damping and stiffness.
    r, q0, q1 : ndarray, (ndof,)
        Vectors of the DOF size: the circulatory force distribution and the downwash Q's coefficients.
    """

    a: float
    c: float | None
    mass: np.ndarray
    damping: np.ndarray
    stiffness: np.ndarray
    r: np.ndarray
    q0: np.ndarray
    q1: np.ndarray

    @property
    def ndof(self) -> int:
        """The number of degrees of freedom (2 or 3)."""
        return self.mass.shape[0]


def theodorsen_operators(a: float, c: float | None = None) -> AeroOperators:
    """The matrices of Theodorsen's P, M_α, M_β (NACA Report 496) for pivot ``a`` and hinge ``c``.

    Parameters
    ----------
    a : float
        Pivot (elastic axis), semichords aft of mid-chord.
    c : float or None, optional
        Hinge, semichords aft of mid-chord; ``None`` gives the 2-DOF (h, α) operators.

    Returns
    -------
    AeroOperators

    Notes
    -----
    Written out (ρ = U = b = 1, prime = d/ds):

        P   = −[π α' + π h'' − π a α'' − T4 β' − T1 β''] − 2π C Q
        M_α = −[π(½ − a) α' + π(1/8 + a²) α'' − π a h'' + (T4 + T10) β
                + (T1 − T8 − (c − a)T4 + T11/2) β' − (T7 + (c − a)T1) β''] + 2π(a + ½) C Q
        M_β = −[(−2T9 − T1 + T4(a − ½)) α' + 2T13 α'' − T1 h'' + (T5 − T4T10) β/π
                − T4T11 β'/(2π) − T3 β''/π] − T12 C Q
        Q   = α + h' + (½ − a) α' + T10 β/π + T11 β'/(2π)
    """
    pi = math.pi
    if c is None:
        mass = np.array([[pi, -pi * a], [-pi * a, pi * (0.125 + a * a)]])
        damping = np.array([[0.0, pi], [0.0, pi * (0.5 - a)]])
        stiffness = np.zeros((2, 2))
        r = np.array([-2.0 * pi, 2.0 * pi * (a + 0.5)])
        q0 = np.array([0.0, 1.0])
        q1 = np.array([1.0, 0.5 - a])
        return AeroOperators(a, None, mass, damping, stiffness, r, q0, q1)

    T = t_functions(c, a)
    mass = np.array(
        [
            [pi, -pi * a, -T.T1],
            [-pi * a, pi * (0.125 + a * a), -(T.T7 + (c - a) * T.T1)],
            [-T.T1, 2.0 * T.T13, -T.T3 / pi],
        ]
    )
    damping = np.array(
        [
            [0.0, pi, -T.T4],
            [0.0, pi * (0.5 - a), T.T1 - T.T8 - (c - a) * T.T4 + 0.5 * T.T11],
            [0.0, -2.0 * T.T9 - T.T1 + T.T4 * (a - 0.5), -T.T4 * T.T11 / (2.0 * pi)],
        ]
    )
    stiffness = np.array(
        [
            [0.0, 0.0, 0.0],
            [0.0, 0.0, T.T4 + T.T10],
            [0.0, 0.0, (T.T5 - T.T4 * T.T10) / pi],
        ]
    )
    r = np.array([-2.0 * pi, 2.0 * pi * (a + 0.5), -T.T12])
    q0 = np.array([0.0, 1.0, T.T10 / pi])
    q1 = np.array([1.0, 0.5 - a, T.T11 / (2.0 * pi)])
    return AeroOperators(a, c, mass, damping, stiffness, r, q0, q1)


def aero_matrix(k: float, ops: AeroOperators, lift_deficiency: complex | None = None):
    """Complex aerodynamic matrices at reduced frequency k (Theodorsen signs, ρ = U = b = 1).

    Parameters
    ----------
    k : float
        Reduced frequency k = ωb/U.
    ops : AeroOperators
        From :func:`theodorsen_operators`.
    lift_deficiency : complex, optional
        Replaces C(k) (for example by an approximation of it); by default C(k) is Theodorsen's
        function.

    Returns
    -------
    total, noncirculatory, circulatory : ndarray of complex, (ndof, ndof)
        Such that the amplitude of F is ``total @ q_hat`` for q = Re[q_hat e^{iks}]
        (total = noncirculatory + circulatory).
    """
    ck = theodorsen_function(k) if lift_deficiency is None else complex(lift_deficiency)
    ik = 1j * k
    nc = -(ik * ik * ops.mass + ik * ops.damping + ops.stiffness)
    circ = ck * np.outer(ops.r, ops.q0 + ik * ops.q1)
    return nc + circ, nc, circ


# --------------------------------------------------------------------------------------------------
# Harmonic loads in the project's conventions
# --------------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class HarmonicLoads:
    """Complex load amplitudes of a harmonic motion, project conventions (see module docstring).

    Cl(t) = Re[cl e^{iωt}], likewise cm and ch. Cl over ½ρU²c, Cm and Ch over ½ρU²c².

    Parameters
    ----------
    k : float
        Reduced frequency k = ωc/(2U).
    cl, cm, ch : complex
        Lift (up), moment about ``moment_about`` (nose-up) and hinge moment (+β sense; ``None``
        without a flap).
    cl_circulatory, cm_circulatory, ch_circulatory : complex
        The parts multiplied by C(k).
    cl_noncirculatory, cm_noncirculatory, ch_noncirculatory : complex
        The rest, in Theodorsen's split (total = circulatory + noncirculatory).
    cm_pivot : complex
        The moment about the pivot, the one that does work with α̇.
    pivot, hinge, moment_about : float
        x/c from the leading edge (``hinge`` None without a flap).
    alpha, h, beta : complex
        The complex motion amplitudes used (α, β in rad; h in chords, positive up).
    """

    k: float
    cl: complex
    cm: complex
    ch: complex | None
    cl_circulatory: complex
    cm_circulatory: complex
    ch_circulatory: complex | None
    cl_noncirculatory: complex
    cm_noncirculatory: complex
    ch_noncirculatory: complex | None
    cm_pivot: complex
    pivot: float
    hinge: float | None
    moment_about: float
    alpha: complex
    h: complex
    beta: complex


def _to_project(F: np.ndarray, pivot: float, moment_about: float, has_flap: bool):
    """Theodorsen generalised forces → (cl, cm about ``moment_about``, cm about pivot, ch)."""
    cl = complex(-F[0])
    cm_pivot = complex(0.5 * F[1])
    cm = cm_pivot + cl * (moment_about - pivot)
    ch = complex(0.5 * F[2]) if has_flap else None
    return cl, cm, cm_pivot, ch


def harmonic_loads(
    k: float,
    alpha0: float = 0.0,
    h0: float = 0.0,
    beta0: float = 0.0,
    phase_alpha: float = 0.0,
    phase_h: float = 0.0,
    phase_beta: float = 0.0,
    pivot: float = 0.25,
    hinge: float | None = None,
    moment_about: float | None = None,
) -> HarmonicLoads:
    """Theodorsen (1935) loads of a flat plate with an optional flap in harmonic motion.

    Parameters
    ----------
    k : float
        Reduced frequency k = ωc/(2U), finite and ≥ 0; ω = 2kU/c.
    alpha0, h0, beta0 : float, optional
        Amplitudes (project conventions, docs/formulation.md §1)::

            α(t) = Re[α0 e^{i(ωt + phase_alpha)}]   [rad, nose-up]
            h(t) = Re[h0 e^{i(ωt + phase_h)}]       [chords, pivot heave, positive UP]
            β(t) = Re[β0 e^{i(ωt + phase_beta)}]    [rad, trailing-edge down]

    phase_alpha, phase_h, phase_beta : float, optional
        Their phases [rad].
    pivot : float, optional
        x_p/c from the leading edge (default 0.25).
    hinge : float or None, optional
        x_b/c from the leading edge, in (0, 1]; ``None`` means no flap (β0 must then be 0).
    moment_about : float or None, optional
        x/c of the point of the returned ``cm``, the pivot by default.

    Returns
    -------
    HarmonicLoads
        Cl(t) = Re[cl e^{iωt}] etc. Cl over ½ρU²c, Cm and Ch over ½ρU²c²; Cm nose-up, Ch positive
        in the +β sense.

    Raises
    ------
    ValueError
        If k is negative or not finite, β0 ≠ 0 without a hinge, or the hinge is outside (0, 1].

    Notes
    -----
    The Theodorsen formulas and the sign conversions are in the module docstring and in
    :func:`theodorsen_operators`.
    """
    if not (k >= 0.0 and math.isfinite(k)):
        raise ValueError(f"k = {k!r}: the reduced frequency must be finite and >= 0")
    if hinge is None and beta0 != 0.0:
        raise ValueError("beta0 != 0 needs a flap: give hinge (x_b/c)")
    if hinge is not None and not (0.0 < hinge <= 1.0):
        raise ValueError(f"hinge = {hinge!r}: x_b/c must lie in (0, 1]")
    if moment_about is None:
        moment_about = pivot
    a = pivot_to_a(pivot)
    c = None if hinge is None else hinge_to_c(hinge)
    ops = theodorsen_operators(a, c)

    alpha_hat = alpha0 * np.exp(1j * phase_alpha)
    h_hat = h0 * np.exp(1j * phase_h)
    beta_hat = beta0 * np.exp(1j * phase_beta)
    q = [-2.0 * h_hat, alpha_hat]  # Theodorsen: h/b, positive down
    if c is not None:
        q.append(beta_hat)
    q = np.array(q, dtype=complex)

    total, nc, circ = aero_matrix(k, ops)
    has_flap = c is not None
    cl, cm, cm_pivot, ch = _to_project(total @ q, pivot, moment_about, has_flap)
    cl_c, cm_c, _, ch_c = _to_project(circ @ q, pivot, moment_about, has_flap)
    cl_n, cm_n, _, ch_n = _to_project(nc @ q, pivot, moment_about, has_flap)
    return HarmonicLoads(
        k=float(k),
        cl=cl,
        cm=cm,
        ch=ch,
        cl_circulatory=cl_c,
        cm_circulatory=cm_c,
        ch_circulatory=ch_c,
        cl_noncirculatory=cl_n,
        cm_noncirculatory=cm_n,
        ch_noncirculatory=ch_n,
        cm_pivot=cm_pivot,
        pivot=float(pivot),
        hinge=None if hinge is None else float(hinge),
        moment_about=float(moment_about),
        alpha=complex(alpha_hat),
        h=complex(h_hat),
        beta=complex(beta_hat),
    )


# --------------------------------------------------------------------------------------------------
# Steady thin-aerofoil theory with a flap
# --------------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class SteadyLoads:
    """Steady thin-aerofoil loads of a flat plate at α with a flap at β (project conventions).

    Parameters
    ----------
    a0, a1, a2 : float
        The Glauert coefficients of docs/formulation.md (a0 is the LESP).
    cl : float
        Lift coefficient (up), over ½ρU²c.
    cm : float
        Moment coefficient about the pivot (nose-up), over ½ρU²c².
    ch : float or None
        Hinge moment coefficient about the hinge (+β sense), over ½ρU²c² (``None`` without a flap).
    """

    a0: float
    a1: float
    a2: float
    cl: float
    cm: float
    ch: float | None


def steady_thin_aerofoil(
    alpha: float = 0.0, beta: float = 0.0, pivot: float = 0.25, hinge: float | None = None
) -> SteadyLoads:
    """Steady (quasi-steady) thin-aerofoil theory of a flat plate with a plain flap.

    Parameters
    ----------
    alpha : float, optional
        Angle of attack [rad], nose-up.
    beta : float, optional
        Flap deflection [rad], trailing-edge down; must be 0 without a hinge.
    pivot : float, optional
        x_p/c of the moment point (default 0.25).
    hinge : float or None, optional
        x_b/c of the hinge; None: no flap.

    Returns
    -------
    SteadyLoads

    Raises
    ------
    ValueError
        If ``beta`` ≠ 0 without a hinge.

    Notes
    -----
    With the hinge at θ_h (x_b/c = (1 − cos θ_h)/2) the flap camber slope is −β aft of θ_h, so

        A0  = α + β (1 − θ_h/π)                  (hinge 0.75c: θ_h = 2π/3, A0 = α + β/3)
        A_n = 2β sin(nθ_h) / (nπ),  n ≥ 1
        Cl  = 2π(A0 + A1/2) = 2πα + 2β(π − θ_h + sin θ_h)
        Cm about the leading edge = −(π/2)(A0 + A1 − A2/2); about the pivot add Cl·x_p/c.

    The hinge moment is the k → 0 limit of Theodorsen's M_β,
    Ch = −[(T5 − T4T10)β/π + T12(α + T10β/π)]/2, the same integral of the steady pressure.
    """
    if hinge is None:
        if beta != 0.0:
            raise ValueError("beta != 0 needs a flap: give hinge (x_b/c)")
        theta_h = math.pi
    else:
        theta_h = math.acos(1.0 - 2.0 * hinge)
    a0 = alpha + beta * (1.0 - theta_h / math.pi)
    a1 = 2.0 * beta * math.sin(theta_h) / math.pi
    a2 = 2.0 * beta * math.sin(2.0 * theta_h) / (2.0 * math.pi)
    cl = 2.0 * math.pi * (a0 + 0.5 * a1)
    cm_le = -0.5 * math.pi * (a0 + a1 - 0.5 * a2)
    cm = cm_le + cl * pivot
    ch = None
    if hinge is not None:
        T = t_functions(hinge_to_c(hinge), pivot_to_a(pivot))
        ch = -0.5 * ((T.T5 - T.T4 * T.T10) * beta / math.pi + T.T12 * (alpha + T.T10 * beta / math.pi))
    return SteadyLoads(a0=a0, a1=a1, a2=a2, cl=cl, cm=cm, ch=ch)
