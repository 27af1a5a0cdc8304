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
from dataclasses import dataclass

import numpy as np

__all__ = ["KelvinSolution", "solve_tev", "solve_tev_lev", "bound_circulation"]


def bound_circulation(a: np.ndarray, chord: float, u_ref: float) -> float:
    """Γ_b = π c U (A_0 + A_1/2), clockwise positive [length²/time]."""
    return math.pi * chord * u_ref * (a[0] + 0.5 * a[1])


@dataclass(frozen=True)
class KelvinSolution:
    gamma_tev: float
    gamma_lev: float
    a: np.ndarray  # the Fourier coefficients A_0..A_M with the new vortices included


def solve_tev(a0: np.ndarray, a_t: np.ndarray, s: float, chord: float, u_ref: float) -> KelvinSolution:
    k = math.pi * chord * u_ref
    gt = -(k * (a0[0] + 0.5 * a0[1]) + s) / (1.0 + k * (a_t[0] + 0.5 * a_t[1]))
    return KelvinSolution(gt, 0.0, a0 + gt * a_t)


def solve_tev_lev(a0, a_t, a_l, s, target_a0, chord, u_ref) -> KelvinSolution:
    k = math.pi * chord * u_ref
    m = np.array([[1.0 + k * (a_t[0] + 0.5 * a_t[1]), 1.0 + k * (a_l[0] + 0.5 * a_l[1])], [a_t[0], a_l[0]]])
    rhs = np.array([-(k * (a0[0] + 0.5 * a0[1]) + s), target_a0 - a0[0]])
    det = m[0, 0] * m[1, 1] - m[0, 1] * m[1, 0]
    if not (abs(det) > 1e-300 and math.isfinite(det)):
        raise FloatingPointError(f"Kelvin/LESP system is singular (det = {det!r}); LEV too close to the TEV?")
    gt = (rhs[0] * m[1, 1] - m[0, 1] * rhs[1]) / det
    gl = (m[0, 0] * rhs[1] - rhs[0] * m[1, 0]) / det
    return KelvinSolution(gt, gl, a0 + gt * a_t + gl * a_l)
