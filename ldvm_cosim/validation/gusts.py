"""Gust validation cases: Küssner (sharp-edged gust) and Sears (sinusoidal gust) on a fixed flat plate.

Both run the solver with the plate at rest at zero incidence (no LEVs) and the gust as the step's
``gust`` input (the value reaching the leading edge at the end of each step), and compare C_l with
linear theory. The amplitude is small (w/U = 10⁻³ by default) because the solver convects its wake
with the gust, which linear theory leaves out (an effect of order (w/U)²).
"""

from __future__ import annotations

import math

import numpy as np

__all__ = ["kussner_run", "kussner_error", "sears_run", "sears_error"]


def _plate(dt: float):
    """A fresh solver (time step ``dt``) with the flat plate reset to rest at zero incidence, and that body state."""
    from ..aero.config import SolverConfig
    from ..aero.solver import AeroSolver
    from ..aero.state import BodyState

    solver = AeroSolver(SolverConfig(dt=dt))
    body = BodyState()
    solver.reset(body)
    return solver, body


def kussner_run(s_end: float = 10.0, dt: float = 0.015, w: float = 1e-3):
    """Sharp-edged gust of ``w`` (w/U) entering at t = 0: (s = 2Ut/c, C_l / (2π w/U)) per step.

    Parameters
    ----------
    s_end : float, optional
        The run's length in semichords travelled, s = 2Ut/c.
    dt : float, optional
        The step [c/U].
    w : float, optional
        The gust w/U, positive up.

    Returns
    -------
    s : ndarray
        s at the end of each step.
    ratio : ndarray
        C_l / (2π w/U), to compare with Küssner's function ψ(s).
    """
    solver, body = _plate(dt)
    n = int(round(0.5 * s_end / dt))
    cl = np.array([solver.step(body, dt, gust=w).cl for _ in range(n)])
    return 2.0 * dt * np.arange(1, n + 1), cl / (2.0 * math.pi * w)


def kussner_error(s_end: float = 10.0, dt: float = 0.015, s_from: float = 2.0, every: int = 10):
    """Largest |C_l/(2π w/U) − ψ(s)| over s ≥ ``s_from`` (every ``every``-th step; ψ exact).

    Parameters
    ----------
    s_end : float, optional
        The run's length, s = 2Ut/c.
    dt : float, optional
        The step [c/U].
    s_from : float, optional
        The first s compared.
    every : int, optional
        Compare every ``every``-th step.

    Returns
    -------
    float
        The largest difference from :func:`ldvm_cosim.theory.wagner.kussner`.
    """
    from ..theory.wagner import kussner

    s, ratio = kussner_run(s_end, dt)
    keep = np.flatnonzero(s >= s_from)[::every]
    return float(np.max(np.abs(ratio[keep] - kussner(s[keep]))))


def sears_run(k: float, cycles: int = 4, dt: float = 0.015, w: float = 1e-3):
    """A gust w sin(ωt) at the leading edge from t = 0 (ω = 2kU/c): (t, C_l, ω).

    Parameters
    ----------
    k : float
        The reduced frequency ωc/2U (c = U = 1).
    cycles : int, optional
        Periods to run.
    dt : float, optional
        The step [c/U].
    w : float, optional
        The gust amplitude w/U, positive up.

    Returns
    -------
    t : ndarray
        The steps' end times [c/U].
    cl : ndarray
        C_l per step.
    omega : float
        ω [rad per c/U].
    """
    solver, body = _plate(dt)
    omega = 2.0 * k
    n = int(round(cycles * 2.0 * math.pi / omega / dt))
    t = dt * np.arange(1, n + 1)
    cl = np.array([solver.step(body, dt, gust=w * math.sin(omega * tk)).cl for tk in t])
    return t, cl, omega


def sears_error(k: float, cycles: int = 4, dt: float = 0.015, w: float = 1e-3):
    """First harmonic of C_l over the last cycle against Sears (gust at the leading edge).

    The fit over the last cycle has a mean, a linear drift and the first harmonic. The gust is
    Im(w e^{iωt}) = Re(−i w e^{iωt}), so the expected amplitude is −i times
    :func:`ldvm_cosim.theory.sears.gust_lift_coefficient`.

    Parameters
    ----------
    k : float
        The reduced frequency ωc/2U.
    cycles : int, optional
        Periods to run.
    dt : float, optional
        The step [c/U].
    w : float, optional
        The gust amplitude w/U.

    Returns
    -------
    rel_error : float
        Relative error of the complex amplitude.
    amplitude_error : float
        |got|/|want| − 1.
    phase_error : float
        arg(got/want) [rad].
    """
    from ..theory.sears import gust_lift_coefficient

    t, cl, omega = sears_run(k, cycles, dt, w)
    last = t > t[-1] - 2.0 * math.pi / omega - 1e-9
    tt, y = t[last], cl[last]
    basis = np.column_stack([np.ones_like(tt), tt - tt.mean(), np.cos(omega * tt), np.sin(omega * tt)])
    c0, c1, a, b = np.linalg.lstsq(basis, y, rcond=None)[0]
    # the gust is Im(w e^{iωt}) = Re(−i w e^{iωt}); C_l = a cos + b sin = Re((a − ib) e^{iωt})
    got = complex(a, -b)
    want = gust_lift_coefficient(k, w) * (-1j)
    return abs(got - want) / abs(want), abs(got) / abs(want) - 1.0, float(np.angle(got / want))
