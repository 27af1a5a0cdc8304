"""The explicit state every structural component of this package keeps, read the same way.

A component integrated by Newmark's method (the typical section, the flexible plate, the section
carrying a plate) holds, between steps, the time ``_t``, the number of steps ``_n``, and three
vectors over its degrees of freedom: the displacement ``_x``, the velocity ``_v`` and the
generalised force acting now ``_f``. :class:`NewmarkState` gives them to callers as read-only
properties (copies of the vectors), so the components' state accessors are written once. What the
degrees of freedom are, and their units, is each component's own (its class docstring).
"""

from __future__ import annotations

import numpy as np

__all__ = ["NewmarkState"]


class NewmarkState:
    """Read-only access to ``_t``, ``_n``, ``_x``, ``_v`` and ``_f`` (see the module docstring)."""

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
