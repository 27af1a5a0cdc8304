"""Body kinematics: the body-to-inertial frame transform and the sub-step interpolation of states.

Inertial frame: fixed to the undisturbed fluid, x downstream, z up; the pivot starts at x = 0 and
moves in −x at the forward speed. A body point at chord position x (from the LE) with camber η sits at

    X = X_p + (x − x_p) cos α + η sin α,     Z = h − (x − x_p) sin α + η cos α,

so the chord direction is t = (cos α, −sin α) and the upward normal n = (sin α, cos α). A velocity
(U_X, U_Z) has body components u = U_X cos α − U_Z sin α (along the chord, towards the TE) and
w = U_X sin α + U_Z cos α (along the normal).
"""

from __future__ import annotations

import math


from .state import BodyState

__all__ = ["to_inertial", "hermite_states"]


def to_inertial(x_rel, eta, alpha, x_pivot, h):
    """Inertial (X, Z) of body points.

    Parameters
    ----------
    x_rel : float or ndarray
        x − x_p [length], along the chord towards the TE.
    eta : float or ndarray
        Camber η [length], positive up.
    alpha : float
        Pitch [rad], positive nose-up.
    x_pivot : float
        Inertial X of the pivot [length].
    h : float
        Heave of the pivot [length], positive up.

    Returns
    -------
    X, Z : float or ndarray
        X = X_p + (x − x_p) cos α + η sin α, Z = h − (x − x_p) sin α + η cos α [length].
    """
    ca, sa = math.cos(alpha), math.sin(alpha)
    return x_pivot + x_rel * ca + eta * sa, h - x_rel * sa + eta * ca


def _hermite(y0, d0, y1, d1, h, s):
    """Cubic Hermite value and derivative at fraction s of an interval of length h."""
    s2, s3 = s * s, s * s * s
    y = (2 * s3 - 3 * s2 + 1) * y0 + (s3 - 2 * s2 + s) * h * d0 + (-2 * s3 + 3 * s2) * y1 + (s3 - s2) * h * d1
    dy = ((6 * s2 - 6 * s) * y0 + (3 * s2 - 4 * s + 1) * h * d0 + (-6 * s2 + 6 * s) * y1 + (3 * s2 - 2 * s) * h * d1) / h
    return y, dy


def hermite_states(b0: BodyState, b1: BodyState, interval: float, n: int) -> list[BodyState]:
    """The n states at fractions k/n (k = 1…n) of ``interval`` between ``b0`` and ``b1``.

    α, h, β and the modal coordinates q_j follow cubic Hermite interpolation of their values and
    rates at both ends; the forward speed (when given) varies linearly.

    Parameters
    ----------
    b0, b1 : BodyState
        The states at the start and the end of the interval. They have as many modal
        coordinates: the solver has checked ``b1``, and ``b0`` is a state it accepted.
    interval : float
        The interval's length [time unit].
    n : int
        The number of states.

    Returns
    -------
    list of BodyState
        The n states; the last is ``b1`` itself.
    """
    out = []
    for k in range(1, n):
        s = k / n
        a, ad = _hermite(b0.alpha, b0.alpha_dot, b1.alpha, b1.alpha_dot, interval, s)
        hh, hd = _hermite(b0.h, b0.h_dot, b1.h, b1.h_dot, interval, s)
        be, bd = _hermite(b0.beta, b0.beta_dot, b1.beta, b1.beta_dot, interval, s)
        if b0.u is None and b1.u is None:
            u = None
        else:
            u0 = b0.u if b0.u is not None else b1.u
            u1 = b1.u if b1.u is not None else b0.u
            u = (1 - s) * u0 + s * u1
        q, qd = (), ()
        if b1.q:
            pairs = [_hermite(b0.q[j], b0.q_dot[j], b1.q[j], b1.q_dot[j], interval, s) for j in range(len(b1.q))]
            q, qd = tuple(p[0] for p in pairs), tuple(p[1] for p in pairs)
        out.append(BodyState(a, ad, hh, hd, be, bd, u, q, qd))
    out.append(b1)
    return out


def extrapolated_start(b1: BodyState, interval: float) -> BodyState:
    """The state ``interval`` before ``b1`` if the body had moved at ``b1``'s rates.

    Used when a solver's first step has no known start state.

    Parameters
    ----------
    b1 : BodyState
        The state at the end of the interval.
    interval : float
        The interval's length [time unit].

    Returns
    -------
    BodyState
        The values moved back linearly at ``b1``'s rates, the rates and forward speed ``b1``'s.
    """
    return BodyState(
        b1.alpha - b1.alpha_dot * interval, b1.alpha_dot,
        b1.h - b1.h_dot * interval, b1.h_dot,
        b1.beta - b1.beta_dot * interval, b1.beta_dot,
        b1.u,
        tuple(v - r * interval for v, r in zip(b1.q, b1.q_dot)), b1.q_dot,
    )
