"""Kelvin's theorem and the leading-edge suction criterion, solved directly.

The Fourier coefficients are affine in the strengths of the vortices shed in this step:
A = A⁰ + Γ_t a_t + Γ_l a_l, where A⁰ holds the body motion and the existing wake, and a_t, a_l are the
coefficients induced by a unit TEV / LEV at their placement points. With the bound circulation
Γ_b = πcU(A_0 + A_1/2), Kelvin's theorem Γ_b + Γ_t + Γ_l + Σ Γ_free + Γ_removed = 0 and, when
shedding, the LESP condition A_0 = ±LESP_crit are one or two linear equations:

* 1×1 (TEV only):  (1 + πcU(a_t0 + a_t1/2)) Γ_t = −(Γ_b⁰ + S)
* 2×2 (TEV + LEV): the same Kelvin row with the LEV column, and a_t0 Γ_t + a_l0 Γ_l = ±LESP_crit − A⁰_0

S = Σ Γ_free + Γ_removed is the circulation already in the flow (removed vortices included).
No iteration: the solution is exact to round-off.
"""

from __future__ import annotations

import math

import numpy as np
from .jit import njit

__all__ = ["kelvin_tev", "kelvin_tev_lev", "bound_circulation"]


def bound_circulation(a, chord: float, u_ref: float) -> float:
    """The bound circulation Γ_b = π c U (A_0 + A_1/2), clockwise positive.

    Parameters
    ----------
    a : sequence of float
        The Fourier coefficients A_0, A_1, … (dimensionless).
    chord : float
        c [length].
    u_ref : float
        The reference speed U [length/time].

    Returns
    -------
    float
        Γ_b [length²/time].
    """
    return math.pi * chord * u_ref * (a[0] + 0.5 * a[1])


@njit(cache=True)
def kelvin_tev(a0, a_t, s, k):
    """The 1×1 solve (TEV only): Γ_t and A = A⁰ + Γ_t a_t.

    Parameters
    ----------
    a0 : ndarray of float64
        A⁰, the coefficients without the new vortices.
    a_t : ndarray of float64
        The coefficients a unit TEV induces at its placement point [1/(length²/time)].
    s : float
        S = Σ Γ_free + Γ_removed [length²/time].
    k : float
        πcU [length²/time].

    Returns
    -------
    gt : float
        Γ_t = −(πcU(A⁰_0 + A⁰_1/2) + S) / (1 + πcU(a_t0 + a_t1/2)) [length²/time].
    a : ndarray of float64
        A = A⁰ + Γ_t a_t.
    """
    gt = -(k * (a0[0] + 0.5 * a0[1]) + s) / (1.0 + k * (a_t[0] + 0.5 * a_t[1]))
    a = np.empty(a0.shape[0])
    for j in range(a0.shape[0]):
        a[j] = a0[j] + gt * a_t[j]
    return gt, a


@njit(cache=True)
def kelvin_tev_lev(a0, a_t, a_l, s, target_a0, k):
    """The 2×2 solve (TEV + LEV) with A_0 = ``target_a0`` (±LESP_crit).

    Parameters
    ----------
    a0, a_t : ndarray of float64
        As for :func:`kelvin_tev`.
    a_l : ndarray of float64
        The coefficients a unit LEV induces at its placement point.
    s : float
        S = Σ Γ_free + Γ_removed [length²/time].
    target_a0 : float
        The A_0 to reach, ±LESP_crit.
    k : float
        πcU [length²/time].

    Returns
    -------
    solvable : bool
        False when |det| ≤ 1e-300 or det is not finite (the LEV on top of the TEV).
    det : float
        The determinant of the 2×2 system.
    gt, gl : float
        Γ_t and Γ_l [length²/time]; both 0 when not solvable.
    a : ndarray of float64
        A = A⁰ + Γ_t a_t + Γ_l a_l (a copy of A⁰ when not solvable).
    """
    m00 = 1.0 + k * (a_t[0] + 0.5 * a_t[1])
    m01 = 1.0 + k * (a_l[0] + 0.5 * a_l[1])
    m10 = a_t[0]
    m11 = a_l[0]
    r0 = -(k * (a0[0] + 0.5 * a0[1]) + s)
    r1 = target_a0 - a0[0]
    det = m00 * m11 - m01 * m10
    if not (abs(det) > 1e-300 and math.isfinite(det)):
        return False, det, 0.0, 0.0, a0.copy()
    gt = (r0 * m11 - m01 * r1) / det
    gl = (m00 * r1 - r0 * m10) / det
    a = np.empty(a0.shape[0])
    for j in range(a0.shape[0]):
        a[j] = a0[j] + gt * a_t[j] + gl * a_l[j]
    return True, det, gt, gl, a
