"""The frozen vertical gust: its field in the inertial frame, and the history of inputs that defines it.

A gust enters the solver as one number per step (:meth:`AeroSolver.step`'s ``gust``): the vertical
velocity w (positive up, units of ``u_ref``) that reaches the **leading edge** at the end of the
step. The gust is frozen and convected with the freestream, so in the solver's inertial frame (fixed
to the undisturbed fluid; the aerofoil moves in −X) it does not move:

    w_g(X) = the input given when the leading edge first reached X.

The solver keeps the inputs as a history of points (t_k, X_k, w_k): the time, the leading edge's
inertial X then, and the input. A point is added only when the leading edge has gone upstream of
every earlier point (the "front", the most upstream X reached so far), so the X_k decrease strictly
with k and the field is single-valued even if pitching carries the leading edge back downstream for
a while. Between points the field is a shape-preserving cubic in X (Hermite, with the PCHIP slopes
of :func:`~ldvm_cosim.aero.substep.gust_slopes`); downstream of the oldest point it is the oldest
point's value; upstream of the front (fluid the leading edge has not reached) it is the newest input.

* Before the first step the input is 0: the first point is (t_0, X_LE(t_0), 0), so the field is 0 in
  the fluid downstream of where the leading edge started.
* Between a step's two ends the input is interpolated linearly in time (as the forward speed is; a
  gust has no rate for the cubic Hermite interpolation of α, h, β), one point per sub-step.
* Points farther downstream than the wake reaches (the farthest of the trailing edge and the free
  vortices, plus one chord) are dropped, but for the last one beyond it, which keeps the field
  exact wherever it is used.

:class:`GustHistory` is that history (immutable; part of the solver's state and of its bytes);
:meth:`GustHistory.field` is what the compiled sub-step takes (``substep._gust_at`` evaluates it).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .state import real_number

__all__ = ["GustHistory", "checked_input", "linear_inputs", "reach", "NO_GUST"]

#: The field handed to the compiled sub-step when there is no gust: empty arrays (one set of types).
NO_GUST = (np.zeros(0), np.zeros(0), np.zeros(0), 0.0)


@dataclass(frozen=True, eq=False)
class GustHistory:
    """The gust inputs that define the frozen gust field.

    Attributes
    ----------
    t : ndarray of float64
        The points' times [time unit], oldest first.
    x : ndarray of float64
        The leading edge's inertial X then [length], strictly decreasing.
    w : ndarray of float64
        The inputs there [velocity unit of ``u_ref``, positive up].
    last : float
        The newest input (at the solver's time).
    """

    t: np.ndarray
    x: np.ndarray
    w: np.ndarray
    last: float = 0.0
    nonzero: bool | None = None  # whether any input so far was not 0 (None: look at ``w`` and ``last``)

    def __post_init__(self) -> None:
        if self.nonzero is None:
            object.__setattr__(self, "nonzero", bool(self.last != 0.0 or np.any(self.w != 0.0)))

    @classmethod
    def empty(cls) -> "GustHistory":
        """No input yet.

        Returns
        -------
        GustHistory
            Empty arrays and ``last`` = 0.
        """
        return cls(np.zeros(0), np.zeros(0), np.zeros(0), 0.0)

    @classmethod
    def from_state(cls, scalars: dict, arrays: dict) -> "GustHistory":
        """The history kept in a state's bytes (none in a state written before gusts existed).

        Parameters
        ----------
        scalars, arrays : dict
            The state's scalars (``gust_last``) and arrays (``gust_t``, ``gust_x``, ``gust_w``).

        Returns
        -------
        GustHistory
            The history (empty without ``gust_t``).

        Raises
        ------
        ValueError
            If the arrays differ in length or are not 1-D.
        """
        if "gust_t" not in arrays:
            return cls.empty()
        t, x, w = (np.ascontiguousarray(arrays[k], dtype=np.float64) for k in ("gust_t", "gust_x", "gust_w"))
        if not (t.shape == x.shape == w.shape and t.ndim == 1):
            raise ValueError("the gust history's arrays differ in length")
        return cls(t, x, w, float(scalars.get("gust_last", 0.0)))

    def started(self, t0: float, x_le: float) -> "GustHistory":
        """The first point: the leading edge at ``x_le`` at time ``t0`` with the current input.

        Parameters
        ----------
        t0 : float
            The time [time unit].
        x_le : float
            The leading edge's inertial X [length].

        Returns
        -------
        GustHistory
            A history of that one point.
        """
        return GustHistory(np.array([t0]), np.array([x_le]), np.array([self.last]), self.last)

    def appended(self, t1: float, x_le: float, w: float) -> "GustHistory":
        """The input ``w`` reaching the leading edge at ``x_le`` at time ``t1``.

        A new point if the leading edge has passed the front (x_le below every earlier X); else only the
        newest input changes.

        Parameters
        ----------
        t1 : float
            The time [time unit].
        x_le : float
            The leading edge's inertial X [length].
        w : float
            The input [velocity unit, positive up].

        Returns
        -------
        GustHistory
            The new history.
        """
        nonzero = self.nonzero or w != 0.0
        if not nonzero:  # the field is 0 everywhere: only the front matters (where a gust would start)
            if self.x.shape[0] == 0 or x_le < self.x[-1]:
                return GustHistory(np.array([t1]), np.array([x_le]), np.zeros(1), 0.0, False)
            return self
        if self.x.shape[0] == 0 or x_le < self.x[-1]:
            return GustHistory(np.append(self.t, t1), np.append(self.x, x_le), np.append(self.w, w), w, nonzero)
        return GustHistory(self.t, self.x, self.w, w, nonzero)

    def pruned(self, x_reach: float) -> "GustHistory":
        """Without the points downstream of ``x_reach``, but for the nearest of them.

        Parameters
        ----------
        x_reach : float
            The farthest X where the field can be needed (:func:`reach`) [length].

        Returns
        -------
        GustHistory
            The pruned history (``self`` when nothing is dropped).
        """
        if not self.nonzero:
            return self
        beyond = int(np.count_nonzero(self.x > x_reach))  # a prefix: x decreases
        if beyond < 2:
            return self
        k = beyond - 1
        return GustHistory(self.t[k:].copy(), self.x[k:].copy(), self.w[k:].copy(), self.last, self.nonzero)

    def is_zero(self) -> bool:
        """Whether the field is 0 everywhere (every input so far 0)."""
        return not self.nonzero

    def field(self) -> tuple:
        """(X increasing, w, dw/dX, newest input) for the compiled sub-step.

        Returns
        -------
        tuple
            The points' X [length] in increasing order, their w, the slopes of the shape-preserving
            cubic Hermite interpolant there (:func:`~ldvm_cosim.aero.substep.gust_slopes`), and the
            newest input (upstream of the front); :data:`NO_GUST` when the field is 0 everywhere (the
            sub-step then runs exactly the arithmetic it runs without a gust).
        """
        if self.x.shape[0] == 0 or self.is_zero():
            return NO_GUST
        from .substep import gust_slopes

        gx = np.ascontiguousarray(self.x[::-1], dtype=np.float64)
        gw = np.ascontiguousarray(self.w[::-1], dtype=np.float64)
        return (gx, gw, gust_slopes(gx, gw), float(self.last))

    def velocity_at(self, x) -> np.ndarray:
        """w_g at inertial abscissae ``x`` (the compiled sub-step's own rule).

        The cubic Hermite interpolant between points, the oldest value downstream of the oldest
        point, the newest input upstream of the front.

        Parameters
        ----------
        x : array_like
            Inertial X [length].

        Returns
        -------
        ndarray
            w_g [velocity unit, positive up], of the shape of ``x``; 0 with no points.
        """
        x = np.asarray(x, dtype=float)
        if self.x.shape[0] == 0 or self.is_zero():
            return np.zeros_like(x)
        from .substep import gust_velocity

        return gust_velocity(x.ravel(), self.field()).reshape(x.shape)


def checked_input(value, limit: float) -> float:
    """``value`` as a float, checked as a step's gust input.

    Parameters
    ----------
    value : float
        The input [velocity unit of ``u_ref``, positive up].
    limit : float
        The largest magnitude allowed (SPEED_LIMIT × u_ref).

    Returns
    -------
    float
        The value (−0.0 as 0.0).

    Raises
    ------
    ValueError
        Naming ``gust``, if it is not a real number, not finite, or beyond ``limit`` in magnitude.
    """
    w = real_number("step: gust", value)
    if not math.isfinite(w):
        raise ValueError(f"step: gust = {w!r}: must be finite")
    if abs(w) > limit:
        raise ValueError(f"step: gust = {w!r}: |gust| must be <= {limit!r} (SPEED_LIMIT x u_ref)")
    return w + 0.0  # -0.0 as 0.0


def linear_inputs(w0: float, w1: float, n: int) -> list[float]:
    """The inputs at the ends of n equal sub-steps from ``w0`` to ``w1``.

    Linear in time; the last is ``w1`` itself.

    Parameters
    ----------
    w0, w1 : float
        The inputs at the step's start and end.
    n : int
        The number of sub-steps.

    Returns
    -------
    list of float
        n inputs.
    """
    if n == 1:
        return [w1]
    return [w0 + (w1 - w0) * (k / n) for k in range(1, n)] + [w1]


def reach(x_te: float, wake_x: np.ndarray, chord: float) -> float:
    """The farthest X where the field can be needed before the next step.

    The farthest of the trailing edge and the free vortices, plus one chord.

    Parameters
    ----------
    x_te : float
        The trailing edge's inertial X [length].
    wake_x : ndarray
        The free vortices' X [length].
    chord : float
        c [length].

    Returns
    -------
    float
        The X [length].
    """
    far = float(wake_x.max()) if wake_x.shape[0] > 0 else -math.inf
    return max(x_te, far) + chord
