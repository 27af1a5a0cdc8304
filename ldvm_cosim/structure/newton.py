"""Newton's method with a backtracking line search, for the implicit step of a structure with
nonlinear springs.

The Newmark step of a structure whose restoring force f(x) derives from a convex potential solves
R(x) = K_eff (x − x̂) + f(x) − rhs = 0, the gradient of the strictly convex
Φ(x) = ½ (x − x̂)ᵀ K_eff (x − x̂) + V(x) − rhsᵀ x. Each Newton step is shortened (halved) until Φ or
the largest residual component decreases enough, so the iteration converges from any start.
"""

from __future__ import annotations

import numpy as np

__all__ = ["solve_convex"]


def solve_convex(residual, potential, jacobian, x_start, scale, unit, tol: float, max_iter: int, owner: str):
    """x with |R(x)| ≤ ``tol`` · ``scale`` in every component, and the iterations it took.

    Parameters
    ----------
    residual, potential, jacobian : callable
        x → R(x) (ndarray), Φ(x) (float) and ∂R/∂x (ndarray, symmetric positive definite).
    x_start : ndarray
        The first guess (not modified).
    scale : ndarray
        The residual's scale per component (forces of the step's size).
    unit : ndarray
        A displacement unit per component: a step shorter than 1e-14 (|x| + unit) stops the
        iteration as converged (round-off).
    tol : float
        Relative tolerance on the residual.
    max_iter : int
        Newton iterations at most.
    owner : str
        Who solves (for the error message), e.g. ``"TypicalSection.step"``.

    Returns
    -------
    x : ndarray
        The solution.
    iterations : int
        Newton iterations taken.

    Raises
    ------
    RuntimeError
        After ``max_iter`` iterations without convergence.
    """
    x = x_start.copy()
    r, phi = residual(x), potential(x)
    for it in range(1, max_iter + 1):
        dx = -np.linalg.solve(jacobian(x), r)
        slope = float(r @ dx)
        norm_r = float(np.max(np.abs(r)))
        t = 1.0
        while True:  # backtrack until the potential or the residual decreases enough
            x_try = x + t * dx
            r_try, phi_try = residual(x_try), potential(x_try)
            if (float(np.max(np.abs(r_try))) <= (1.0 - 1e-4 * t) * norm_r
                    or phi_try <= phi + 1e-4 * t * slope or t < 1e-10):
                break
            t *= 0.5
        x, r, phi = x_try, r_try, phi_try
        small_step = np.all(np.abs(t * dx) <= 1e-14 * (np.abs(x) + unit))
        if np.all(np.abs(r) <= tol * scale) or small_step:
            return x, it
    raise RuntimeError(f"{owner}: Newton's method did not converge in {max_iter} iterations (residual {r!r})")
