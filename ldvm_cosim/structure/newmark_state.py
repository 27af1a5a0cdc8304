"""The explicit state every structural component of this package keeps, read the same way.

A component integrated by Newmark's method (the typical section, the flexible plate, the section
carrying a plate) holds, between steps, the time ``_t``, the number of steps ``_n``, and three
vectors over its degrees of freedom: the displacement ``_x``, the velocity ``_v`` and the
generalised force acting now ``_f``. :class:`NewmarkState` gives them to callers as read-only
properties (copies of the vectors), so the components' state accessors are written once. What the
degrees of freedom are, and their units, is each component's own (its class docstring).

It also holds the parts of Newmark's step that the components share, for a component with
``mass_matrix``, ``damping_matrix`` and Newmark's ``gamma`` and ``beta``: the check of the step, the
effective stiffness K_eff = M/(β dt²) + γ C/(β dt) (cached for the last dt), the predictor
x̂ = x + dt ẋ + (½ − β) dt² ẍ, v̂ = ẋ + (1 − γ) dt ẍ, and the corrector ẍ₁ = (x₁ − x̂)/(β dt²),
ẋ₁ = v̂ + γ dt ẍ₁. What acts on the step (forces, springs, base motion) and how x₁ is solved for
are each component's.
"""

from __future__ import annotations

import math

import numpy as np

__all__ = ["NewmarkState"]


class NewmarkState:
    """Read-only access to ``_t``, ``_n``, ``_x``, ``_v`` and ``_f``, and Newmark's shared step parts
    (see the module docstring; a subclass sets ``_eff_cache = None`` when it is built)."""

    @property
    def time(self) -> float:
        """The time t now [time]."""
        return self._t

    @property
    def step_count(self) -> int:
        """The number of steps taken since t = 0."""
        return self._n

    @property
    def displacement(self) -> np.ndarray:
        """The displacement x now (a copy), in the component's degrees of freedom."""
        return self._x.copy()

    @property
    def velocity(self) -> np.ndarray:
        """The velocity ẋ now (a copy)."""
        return self._v.copy()

    @property
    def force(self) -> np.ndarray:
        """The generalised force Q acting now (a copy), per unit span."""
        return self._f.copy()

    def _step_size(self, dt) -> float:
        """``dt`` as a float, or ``ValueError`` naming the component's step and the value."""
        owner = f"{type(self).__name__}.step"
        try:
            dt = float(dt)
        except (TypeError, ValueError):
            raise ValueError(f"{owner}: dt = {dt!r}: not a real number") from None
        if not (math.isfinite(dt) and dt > 0):
            raise ValueError(f"{owner}: dt = {dt!r}: must be finite and > 0")
        return dt

    def _effective(self, dt: float) -> np.ndarray:
        """K_eff = M/(β dt²) + γ C/(β dt), cached for the last dt."""
        if self._eff_cache is None or self._eff_cache[0] != dt:
            k_eff = self.mass_matrix / (self.beta * dt * dt) + self.gamma * self.damping_matrix / (self.beta * dt)
            self._eff_cache = (dt, k_eff)
        return self._eff_cache[1]

    def _predict(self, dt: float, a0: np.ndarray):
        """Newmark's predictor (x̂, v̂) from the state now and its acceleration ``a0``."""
        b, g = self.beta, self.gamma
        x0, v0 = self._x, self._v
        return x0 + dt * v0 + (0.5 - b) * dt * dt * a0, v0 + (1.0 - g) * dt * a0

    def _correct(self, dt: float, x1: np.ndarray, x_hat: np.ndarray, v_hat: np.ndarray):
        """Newmark's corrector: the acceleration and velocity (ẍ₁, ẋ₁) that go with ``x1``."""
        a1 = (x1 - x_hat) / (self.beta * dt * dt)
        return a1, v_hat + self.gamma * dt * a1
