"""The vortex-impulse force: an evaluation of the loads that does not go through the pressure.

The impulse of the flow (per unit span, density ρ) is that of all its vorticity, the free vortices
Γ_k at r_k = (X_k, Z_k) and the bound sheet γ dx on the chord:

    I = ρ Σ Γ (−Z, X),    F_X = ρ d/dt Σ Γ Z,    F_Z = −ρ d/dt Σ Γ X

in the inertial axes (X downstream, Z up; docs/formulation.md §7.4). So the force on the foil follows from where the vorticity is and how strong it is, with none of the
pressure integral's terms (the rates Ȧ_n, the leading-edge term). Where the two agree, a feature
of the loads is a feature of the vortex system's motion, not of the way the loads are evaluated.

Only a flat plate: the bound sheet's first moment is then M_1 = ∫_0^c γ x dx = πUc²(A_0/4 + A_1/4
− A_2/8) along the chord, with Γ_b = πcU(A_0 + A_1/2) at the leading edge. The free vortices must
all be kept (no far-wake management: a merge keeps the first moment but a removal does not, and
the bookkeeping below follows each vortex from one step to the next).
"""

from __future__ import annotations

import math

import numpy as np

__all__ = ["vorticity_moments", "impulse_force"]


def vorticity_moments(solver, previous_wake, loads, dt: float, alpha: float) -> tuple[float, float]:
    """(Σ Γ X, Σ Γ Z) of all the vorticity at the time of ``loads`` [Γ in U c; lengths in c].

    The solver evaluates a step's loads with the old free vortices where they were at the start of
    the step (``previous_wake``, the wake before the step), the vortices shed in the step at their
    placement points and the bound sheet at the end of the step; only then does it convect. A vortex
    shed in the step was convected by forward Euler with the velocity stored in ``wake.vx, wake.vz``,
    so its placement point is (x − dt·vx, z − dt·vz).

    Parameters
    ----------
    solver : AeroSolver
        Right after the step that returned ``loads``.
    previous_wake : Wake
        ``solver.wake`` before that step.
    loads : Loads
        What the step returned.
    dt : float
        The step [c/U].
    alpha : float
        The plate's pitch angle at the end of the step [rad, nose up].

    Returns
    -------
    tuple of float
        The first moments about the inertial origin.

    Raises
    ------
    ValueError
        If the wake lost or gained vortices other than the step's new ones (far-wake management).
    """
    wake = solver.wake
    n_new = 2 if loads.lev_shed else 1
    m_old = len(wake.x) - n_new
    if len(previous_wake.x) != m_old:
        raise ValueError(f"vorticity_moments: the wake went from {len(previous_wake.x)} to {len(wake.x)} "
                         f"vortices in a step that shed {n_new}; the impulse needs every vortex kept "
                         "(no far-wake management)")
    gx = float(np.sum(previous_wake.gamma * previous_wake.x))
    gz = float(np.sum(previous_wake.gamma * previous_wake.z))
    new = slice(m_old, None)
    gx += float(np.sum(wake.gamma[new] * (wake.x[new] - dt * wake.vx[new])))
    gz += float(np.sum(wake.gamma[new] * (wake.z[new] - dt * wake.vz[new])))
    a = solver.fourier
    c, u = solver.config.chord, solver.config.u_ref
    gamma_b = math.pi * c * u * (a[0] + 0.5 * a[1])
    m1 = math.pi * u * c * c * (0.25 * a[0] + 0.25 * a[1] - 0.125 * a[2])
    x_cl, z_cl = solver.camber_line()
    gx += gamma_b * float(x_cl[0]) + m1 * math.cos(alpha)
    gz += gamma_b * float(z_cl[0]) - m1 * math.sin(alpha)
    return gx, gz


def impulse_force(gx, gz, dt: float) -> tuple[np.ndarray, np.ndarray]:
    """(F_X, F_Z) per unit ρ from the moments of consecutive steps, by central differences.

    Parameters
    ----------
    gx, gz : array_like
        :func:`vorticity_moments` of steps 0, 1, …, n−1, ``dt`` apart.
    dt : float
        The step [c/U].

    Returns
    -------
    tuple of numpy.ndarray
        The forces at steps 1, …, n−2 [ρ U² c]; divide by ½ for coefficients. The central
        difference cancels a step-to-step (period-2Δt) alternation, so compare it with the pressure
        loads filtered by (1, 2, 1)/4.
    """
    gx, gz = np.asarray(gx, dtype=float), np.asarray(gz, dtype=float)
    return (gz[2:] - gz[:-2]) / (2.0 * dt), -(gx[2:] - gx[:-2]) / (2.0 * dt)
