"""Time-varying camber: the pluggable deformation of the camber line, η_def(x, t).

The solver asks a deformation only for these things, so that a new kind (modal camber shapes for a
flexible foil, say) needs no change in the solver:

* ``breaks`` — chord fractions x/c where ∂η/∂x may jump (quadrature is split there);
* ``shape(xc, body)`` → (η/c, ∂η/∂x, ∂η/∂t / c) at chord fractions ``xc`` for the body state
  ``body`` (a :class:`~ldvm_cosim.aero.state.BodyState`); ∂η/∂t is in 1/time units times c, so the
  solver multiplies η and ∂η/∂t by the chord;
* ``force_weight(xc)`` → the weight w(x)/c of the generalised force conjugate to the deformation
  coordinate: the hinge moment is ∫ Δp w dx with w = (x_b − x) aft of the hinge.

Conventions: η positive up; the flap angle β positive trailing-edge down, so aft of the hinge
η_def = (x_b − x) tan β (negative for β > 0), ∂η/∂x = −tan β, ∂η/∂t = (x_b − x) β̇ sec²β.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["Deformation", "Rigid", "Flap"]


class Deformation:
    """Interface of a camber deformation (see the module docstring)."""

    breaks: tuple[float, ...] = ()

    def shape(self, xc: np.ndarray, body) -> tuple[np.ndarray, np.ndarray, np.ndarray]:  # pragma: no cover
        raise NotImplementedError

    def force_weight(self, xc: np.ndarray) -> np.ndarray:  # pragma: no cover
        raise NotImplementedError


@dataclass(frozen=True)
class Rigid(Deformation):
    """No deformation: η_def = 0; the generalised force is identically zero."""

    def shape(self, xc, body):
        z = np.zeros_like(xc)
        return z, z, z

    def force_weight(self, xc):
        return np.zeros_like(xc)


@dataclass(frozen=True)
class Flap(Deformation):
    """A plain trailing-edge flap hinged at x_b/c = ``hinge``, rotating rigidly by β (TE down +)."""

    hinge: float

    @property
    def breaks(self):
        return (self.hinge,)

    def shape(self, xc, body):
        aft = xc > self.hinge
        arm = np.where(aft, self.hinge - xc, 0.0)  # (x_b − x)/c aft of the hinge, 0 ahead
        t = np.tan(body.beta)
        sec2 = 1.0 + t * t
        eta = arm * t
        slope = np.where(aft, -t, 0.0)
        rate = arm * body.beta_dot * sec2
        return eta, slope, rate

    def force_weight(self, xc):
        return np.where(xc > self.hinge, self.hinge - xc, 0.0)
