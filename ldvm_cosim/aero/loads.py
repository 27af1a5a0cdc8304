"""Aerodynamic loads from the Fourier solution: the pressure integral, and the flat-plate closed forms.

Pressure jump across the camber line (lower minus upper), docs/formulation.md, with one addition:

    Δp(x) = ρ [ √(1 + η_x²) V_t(x) γ(x) + ∂Φ/∂t ],    Φ(x) = ∫_0^x γ dx' + Γ_LE,

with V_t = U cos α + ḣ sin α − α̇ η + u_t the tangential speed of the flow relative to the camber
line (u_t: the free vortices' chordwise velocity) and Φ the jump of the velocity potential across
the sheet. **Γ_LE** is the circulation that has left the plate through the leading edge (the sum of
all LEVs ever shed). Its cut runs from each LEV along its feeding sheet into the leading edge and
then along the plate: the potential jump just aft of the leading edge is Γ_LE, not zero, so that an
LEV shed in one step moves circulation from the plate to the flow without a pressure impulse on the
plate (the same reason the wake's circulation carries no pressure jump across the trailing-edge
wake: the Kutta condition). Without it, each LEV of strength Γ_l adds ρΓ_l/dt over the whole chord.
Check: at the trailing edge Φ(c) = Γ_LE + Γ_b = −Σ Γ_TEV, the potential jump of the TE wake alone.
``lev_pressure_correction=False`` (classic) leaves Γ_LE out.

Forces (per span), with the upward normal n and the chord direction t of the body axes:
normal force N = ∫ Δp dx; chordwise pressure force towards the LE X_p = ∫ Δp η_x dx (non-zero on a
deflected flap); leading-edge suction F_s = πρcU²A_0² (Cs = 2πA_0², Ramesh et al. 2014).
Cl = Cn cos α + (Cs + Cx_p) sin α, Cd = Cn sin α − (Cs + Cx_p) cos α;
Cm = ∫ Δp (x_p − x) dx / (½ρU²c²) (nose-up), Ch = ∫_{x_b}^c Δp (x_b − x) dx / (½ρU²c²) (+β sense);
modal generalised forces C_Qj = ∫ Δp c φ_j(x/c) dx / (½ρU²c²) = ∫₀¹ ΔC_p φ_j d(x/c)
(:func:`generalised_forces`), the same normalisation as Ch.

Closed forms for the rigid flat plate (Ramesh et al. 2014; docs/formulation.md), with the A_1-rate coefficient of
the moment configurable (11/64 from the pressure integral; the classic codes print 3/16); the
Γ_LE correction adds 2Γ̇_LE/U² to Cn and −Γ̇_LE/U² to the moment about the leading edge.

Notes
-----
Two layers: :func:`pressure_coefficients` and :func:`closed_form_coefficients` are the compiled
arithmetic the sub-step calls; :func:`pressure_loads` and :func:`closed_form_loads` are the same
arithmetic called from Python with a :class:`~ldvm_cosim.aero.chord.ChordGrid`, returning
:class:`LoadCoefficients`: the documented entry for evaluating the loads of a given Fourier
solution by hand (analysis, tests of the load formulas).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .kernels import as_f64 as _f64
from .summation import pairwise_sum
from .jit import njit

__all__ = ["LoadCoefficients", "pressure_loads", "closed_form_loads", "pressure_coefficients",
           "closed_form_coefficients", "resolve", "pressure_elements", "coefficients_of", "generalised_forces"]


@dataclass(frozen=True)
class LoadCoefficients:
    """The load coefficients of a Fourier solution (over ½ρU²c, moments over ½ρU²c²).

    Parameters
    ----------
    cn : float
        Normal force, body axes, positive along the upward normal.
    cs : float
        Leading-edge suction, Cs = 2πA_0².
    cx_pressure : float
        Chordwise pressure force towards the LE, Cx_p = ∫ Δp η_x dx / (½ρU²c).
    cl : float
        Lift, Cn cos α + (Cs + Cx_p) sin α, positive up.
    cd : float
        Drag, Cn sin α − (Cs + Cx_p) cos α, positive downstream.
    cm : float
        Pitching moment about the pivot, positive nose-up.
    ch : float
        Hinge moment, positive in the +β sense.
    """

    cn: float
    cs: float
    cx_pressure: float
    cl: float
    cd: float
    cm: float
    ch: float


@njit(cache=True)
def resolve(cn, cs, cxp, cm, ch, ca, sa):
    """The body-axis coefficients and their wind-axis resolution at cos α = ``ca``, sin α = ``sa``.

    Parameters
    ----------
    cn, cs, cxp, cm, ch : float
        Normal force, suction, chordwise pressure force, moment and hinge moment coefficients.
    ca, sa : float
        cos α and sin α.

    Returns
    -------
    tuple of float
        (cn, cs, cx_pressure, cl, cd, cm, ch), with Cl = Cn cos α + (Cs + Cx_p) sin α and
        Cd = Cn sin α − (Cs + Cx_p) cos α.
    """
    cx = cs + cxp
    return cn, cs, cxp, cn * ca + cx * sa, cn * sa - cx * ca, cm, ch


@njit(cache=True)
def pressure_elements(gamma_sin_m, circ_m, w_q, sin_q, a, a_dot, gamma_le_dot, v_t_q, eta_x_q, chord, u_ref):
    """(Δp/ρ) dx at each quadrature point.

    Parameters
    ----------
    gamma_sin_m, circ_m : ndarray
        The grid's matrices giving γ sin θ / (2U) and the bound circulation from the coefficients.
    w_q, sin_q : ndarray
        Quadrature weights and sin θ at the quadrature points.
    a, a_dot : ndarray
        A_n and dA_n/dt.
    gamma_le_dot : float
        dΓ_LE/dt [length²/time²].
    v_t_q : ndarray
        V_t at the quadrature points [length/time].
    eta_x_q : ndarray
        Camber slope there.
    chord, u_ref : float
        c [length] and U [length/time].

    Returns
    -------
    ndarray
        The pressure jump (positive pushing the aerofoil along its upward normal) times the
        point's share of the chord, per unit density [length³/time²].
    """
    c, u = chord, u_ref
    gs_m = gamma_sin_m @ a
    pd_m = circ_m @ a_dot
    n = gs_m.shape[0]
    wdp = np.empty(n)
    for i in range(n):  # (explicit loops: the arithmetic of the array expressions, compiled faster)
        gamma_sin = 2.0 * u * gs_m[i]                          # γ sin θ
        phi_dot = c * u * pd_m[i] + gamma_le_dot               # ∂Φ/∂t
        dp_sin = math.sqrt(1.0 + eta_x_q[i] * eta_x_q[i]) * v_t_q[i] * gamma_sin + phi_dot * sin_q[i]  # (Δp/ρ) sin θ
        wdp[i] = w_q[i] * dp_sin * (0.5 * c)                   # (Δp/ρ) dx at each point
    return wdp


@njit(cache=True)
def coefficients_of(wdp, eta_x_q, xc_q, weight_q, a, ca, sa, chord, u_ref, pivot):
    """The coefficients from the pressure elements ``wdp`` (:func:`pressure_elements`).

    Parameters
    ----------
    wdp : ndarray
        (Δp/ρ) dx at the quadrature points.
    eta_x_q, xc_q, weight_q : ndarray
        Camber slope, x/c and hinge-moment weight (x_b − x)/c at the quadrature points.
    a : ndarray
        A_n (A_0 gives the suction).
    ca, sa : float
        cos α and sin α.
    chord, u_ref, pivot : float
        c [length], U [length/time], x_p/c.

    Returns
    -------
    tuple of float
        The tuple of :func:`resolve`.
    """
    c, u = chord, u_ref
    n = wdp.shape[0]
    wdp_x = np.empty(n)
    wdp_m = np.empty(n)
    wdp_h = np.empty(n)
    for i in range(n):
        wdp_x[i] = wdp[i] * eta_x_q[i]
        wdp_m[i] = wdp[i] * (pivot - xc_q[i])
        wdp_h[i] = wdp[i] * weight_q[i]
    q = 0.5 * u * u                                            # per unit density
    cn = pairwise_sum(wdp) / (q * c)
    cxp = pairwise_sum(wdp_x) / (q * c)
    cm = pairwise_sum(wdp_m) / (q * c)
    ch = pairwise_sum(wdp_h) / (q * c)
    cs = 2.0 * math.pi * a[0] * a[0]
    return resolve(cn, cs, cxp, cm, ch, ca, sa)


@njit(cache=True)
def generalised_forces(wdp, modal_w, chord, u_ref):
    """The modal generalised forces C_Qj = ∫ ΔC_p φ_j d(x/c).

    Parameters
    ----------
    wdp : ndarray
        (Δp/ρ) dx at the quadrature points (:func:`pressure_elements`).
    modal_w : ndarray
        Shape (n_modes, n_q): the shapes φ_j at the quadrature points, one row a mode.
    chord, u_ref : float
        c [length] and U [length/time].

    Returns
    -------
    ndarray
        C_Qj for each row φ_j, normalised as Ch: Σ (Δp/ρ) dx φ_j / (½U² c). No rows, no forces.
    """
    q = 0.5 * u_ref * u_ref
    m, n = modal_w.shape[0], wdp.shape[0]
    out = np.empty(m)
    row = np.empty(n)
    for j in range(m):
        for i in range(n):
            row[i] = wdp[i] * modal_w[j, i]
        out[j] = pairwise_sum(row) / (q * chord)
    return out


@njit(cache=True)
def pressure_coefficients(gamma_sin_m, circ_m, w_q, sin_q, xc_q, a, a_dot, gamma_le_dot, v_t_q, eta_x_q, weight_q,
                          ca, sa, chord, u_ref, pivot):
    """:func:`pressure_loads` on the grid's arrays, compiled.

    The grid's arrays are ``gamma_sin``, ``circ``, ``weight_q``, ``sin_q``, ``xc_q``; the other
    arguments are those of :func:`pressure_elements` and :func:`coefficients_of`.

    Returns
    -------
    tuple of float
        The tuple of :func:`resolve`.
    """
    wdp = pressure_elements(gamma_sin_m, circ_m, w_q, sin_q, a, a_dot, gamma_le_dot, v_t_q, eta_x_q, chord, u_ref)
    return coefficients_of(wdp, eta_x_q, xc_q, weight_q, a, ca, sa, chord, u_ref, pivot)


@njit(cache=True)
def closed_form_coefficients(gamma_sin_m, w_q, xc_q, a, a_dot, gamma_le_dot, v_n, u_t_q, ca, sa, chord, u_ref, pivot,
                             cm_a1_coeff):
    """:func:`closed_form_loads` on the grid's arrays, compiled.

    The grid's arrays are ``gamma_sin``, ``weight_q``, ``xc_q``; the other arguments are those of
    :func:`closed_form_loads`.

    Returns
    -------
    tuple of float
        The tuple of :func:`resolve` (no chordwise pressure force, no hinge moment).
    """
    c, u = chord, u_ref
    tp = 2.0 * math.pi
    gs_m = gamma_sin_m @ a
    n = gs_m.shape[0]
    wg = np.empty(n)
    wg_x = np.empty(n)
    for i in range(n):
        wg[i] = w_q[i] * u_t_q[i] * (2.0 * u * gs_m[i]) * (0.5 * c)  # u_t γ dx
        wg_x[i] = wg[i] * xc_q[i]
    int_ut_gamma = pairwise_sum(wg)
    int_x_ut_gamma = pairwise_sum(wg_x) * c
    cn = (tp * v_n / u * (a[0] + 0.5 * a[1])
          + tp * c / u * (0.75 * a_dot[0] + 0.25 * a_dot[1] + 0.125 * a_dot[2])
          + 2.0 / (u * u * c) * int_ut_gamma
          + 2.0 * gamma_le_dot / (u * u))
    cm_le = (-tp * (v_n / u * (0.25 * a[0] + 0.25 * a[1] - 0.125 * a[2])
                    + c / u * (7.0 / 16.0 * a_dot[0] + cm_a1_coeff * a_dot[1] + a_dot[2] / 16.0 - a_dot[3] / 64.0))
             - 2.0 / (u * u * c * c) * int_x_ut_gamma
             - gamma_le_dot / (u * u))
    cm = cn * pivot + cm_le
    cs = tp * a[0] * a[0]
    return resolve(cn, cs, 0.0, cm, 0.0, ca, sa)


def pressure_loads(grid, a, a_dot, gamma_le_dot, v_t_q, eta_x_q, weight_q, alpha, chord, u_ref, pivot) -> LoadCoefficients:
    """Loads by integrating Δp on the quadrature grid.

    Parameters
    ----------
    grid : ChordGrid
        The chord grid (:class:`~ldvm_cosim.aero.chord.ChordGrid`).
    a, a_dot : array_like
        A_n and dA_n/dt.
    gamma_le_dot : float
        dΓ_LE/dt [length²/time²].
    v_t_q : array_like
        V_t at the quadrature points [length/time].
    eta_x_q : array_like
        Camber slope there.
    weight_q : array_like
        The hinge-moment weight (x_b − x)/c there.
    alpha : float
        Pitch [rad], positive nose-up.
    chord, u_ref : float
        c [length] and U [length/time].
    pivot : float
        x_p/c.

    Returns
    -------
    LoadCoefficients
        The coefficients.
    """
    cn, cs, cxp, cl, cd, cm, ch = pressure_coefficients(
        grid.gamma_sin, grid.circ, grid.weight_q, grid.sin_q, grid.xc_q, _f64(a), _f64(a_dot), float(gamma_le_dot),
        _f64(v_t_q), _f64(eta_x_q), _f64(weight_q), math.cos(alpha), math.sin(alpha), float(chord), float(u_ref),
        float(pivot))
    return LoadCoefficients(cn, cs, cxp, cl, cd, cm, ch)


def closed_form_loads(grid, a, a_dot, gamma_le_dot, v_n, u_t_q, alpha, chord, u_ref, pivot, cm_a1_coeff) -> LoadCoefficients:
    """Rigid flat plate closed forms.

    Parameters
    ----------
    grid : ChordGrid
        The chord grid (:class:`~ldvm_cosim.aero.chord.ChordGrid`).
    a, a_dot : array_like
        A_n and dA_n/dt.
    gamma_le_dot : float
        dΓ_LE/dt [length²/time²].
    v_n : float
        U cos α + ḣ sin α [length/time].
    u_t_q : array_like
        Free-vortex chordwise velocity at the quadrature points [length/time].
    alpha : float
        Pitch [rad], positive nose-up.
    chord, u_ref : float
        c [length] and U [length/time].
    pivot : float
        x_p/c.
    cm_a1_coeff : float
        Coefficient of dA1/dt in the moment (11/64 or the classic 3/16).

    Returns
    -------
    LoadCoefficients
        The coefficients.
    """
    cn, cs, cxp, cl, cd, cm, ch = closed_form_coefficients(
        grid.gamma_sin, grid.weight_q, grid.xc_q, _f64(a), _f64(a_dot), float(gamma_le_dot), float(v_n), _f64(u_t_q),
        math.cos(alpha), math.sin(alpha), float(chord), float(u_ref), float(pivot), float(cm_a1_coeff))
    return LoadCoefficients(cn, cs, cxp, cl, cd, cm, ch)
