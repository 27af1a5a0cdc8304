"""Drive the solver with a prescribed motion and collect the time histories.

``simulate`` is a loop over ``step`` and nothing more: a prescribed run and the same motion fed by
hand through ``AeroSolver.step`` give identical loads. Anything with a ``step(body, dt) -> Loads``
method can be driven (the solver itself, or a wrapper such as the MCAP ``Recorder``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Callable

import numpy as np

from .aero.config import SolverConfig
from .aero.state import BodyState, Loads
from .timeseries import TimeSeries

__all__ = ["History", "simulate", "INPUT_FIELDS", "LOAD_FIELDS", "modal_columns"]

INPUT_FIELDS = ("alpha", "alpha_dot", "h", "h_dot", "beta", "beta_dot")
LOAD_FIELDS = tuple(f for f in Loads.field_names() if f not in ("time", "step"))


def modal_columns(n_modes: int) -> tuple[tuple[str, ...], tuple[str, ...], tuple[str, ...]]:
    """The history's column names of ``n_modes`` modes: ``(q_j…, q_dot_j…, q_force_j…)``, j from 1.

    Parameters
    ----------
    n_modes : int
        The number of modes (0: three empty tuples).

    Returns
    -------
    tuple of tuple of str
        The names of q_j, of q̇_j and of C_Qj, in mode order.
    """
    return tuple(tuple(f"{base}_{j}" for j in range(1, n_modes + 1)) for base in ("q", "q_dot", "q_force"))


@dataclass
class History(TimeSeries):
    """Time histories of a run: ``columns[name]`` is a float64 array per step (``t`` first).

    Columns: t, the inputs (alpha, alpha_dot, h, h_dot, beta, beta_dot) and every field of
    :class:`~ldvm_cosim.aero.state.Loads` (signs and units as there: α nose-up, h up, β trailing-edge
    down positive), and ``gust`` for a run in a gust. With modes (``SolverConfig.modes``), for each
    mode j from 1: ``q_j`` and ``q_dot_j`` (the body state's modal coordinate [dimensionless] and its
    rate [1/time unit]) and ``q_force_j`` (C_Qj, over ½ρU²c²); without modes there are no such
    columns. Access as ``hist["cl"]`` or ``hist.cl``.

    Attributes
    ----------
    config : SolverConfig or None
        The solver's configuration.
    meta : dict
        Free-form metadata.
    """

    config: SolverConfig | None = None
    meta: dict = field(default_factory=dict)


class _Collector:
    """Preallocated columns for ``n`` steps (and ``n_modes`` modes), filled one step at a time."""
    def __init__(self, n, n_modes=0):
        self.n = n
        q, qd, qf = modal_columns(n_modes)
        self.cols = {name: np.empty(n) for name in ("t", *INPUT_FIELDS, *q, *qd, *LOAD_FIELDS, *qf)}
        # (column, BodyState or Loads field, mode index) of the modal columns
        self._modal = tuple((c, src, j) for names, src in ((q, "q"), (qd, "q_dot"), (qf, "q_force"))
                            for j, c in enumerate(names))
        self.k = 0

    def add(self, body: BodyState, loads: Loads):
        """Record one step's inputs and loads."""
        k, c = self.k, self.cols
        c["t"][k] = loads.time
        for name in INPUT_FIELDS:
            c[name][k] = getattr(body, name)
        for name in LOAD_FIELDS:
            c[name][k] = float(getattr(loads, name))
        for name, src, j in self._modal:
            c[name][k] = (loads.q_force if src == "q_force" else getattr(body, src))[j]
        self.k += 1

    def columns(self):
        """The columns of the steps recorded so far."""
        return {k: v[: self.k] for k, v in self.cols.items()}


def simulate(config: SolverConfig | None, motion: Callable[[float], BodyState], duration: float | None = None,
             n_steps: int | None = None, dt: float | None = None, solver=None, stepper=None,
             progress: bool = False, callback: Callable[[int, BodyState, Loads], None] | None = None,
             gust: Callable[[float], float] | None = None) -> History:
    """Run ``motion`` through the solver and return the time histories.

    The step k (1-based) ends at t = t_start + k·dt, where t_start is the solver's time at the start.
    A fresh solver is first told the body state at t_start (``reset(motion(t_start))``). The loop
    calls ``step`` and nothing more, so a prescribed run and the same motion fed by hand through
    ``AeroSolver.step`` give identical loads.

    Parameters
    ----------
    config : SolverConfig or None
        The solver's configuration (ignored when ``solver`` is given).
    motion : callable
        ``t -> BodyState`` (see :mod:`ldvm_cosim.motion`); with modes, its states carry ``q`` and
        ``q_dot`` (e.g. :class:`ldvm_cosim.modal_motion.WithModes`).
    duration : float, optional
        How long [time unit] (rounded to whole steps); or give ``n_steps``.
    n_steps : int, optional
        The number of steps.
    dt : float, optional
        The step [time unit]; default ``config.dt``.
    solver : AeroSolver, optional
        An existing solver to continue.
    stepper : object, optional
        An object with ``step(body, dt)`` wrapping that solver (a Recorder), used instead of
        ``solver.step``; without ``solver``, its ``solver`` attribute is the solver.
    progress : bool, optional
        Show a progress bar.
    callback : callable, optional
        ``callback(k, body, loads)`` after every step.
    gust : callable, optional
        A gust profile ``t -> w`` (:mod:`ldvm_cosim.atmosphere`): ``gust(t)`` at the end of every step
        is the step's ``gust`` (the vertical velocity reaching the leading edge, positive up), and the
        history gets a ``gust`` column. None: no gust (the step is called without the argument).

    Returns
    -------
    History
        One row per step.

    Raises
    ------
    ValueError
        If ``dt`` or ``duration`` is not finite and > 0, neither ``duration`` nor ``n_steps`` is given,
        or ``n_steps`` < 1.
    """
    from .aero.solver import AeroSolver

    if solver is None:
        solver = stepper.solver if stepper is not None and hasattr(stepper, "solver") else AeroSolver(config)
    cfg = solver.config
    dt = cfg.dt if dt is None else float(dt)
    if not (math.isfinite(dt) and dt > 0):
        raise ValueError(f"simulate: dt = {dt!r}: must be finite and > 0")
    if n_steps is None:
        if duration is None:
            raise ValueError("simulate: give duration or n_steps")
        if not (math.isfinite(duration) and duration > 0):
            raise ValueError(f"simulate: duration = {duration!r}: must be finite and > 0")
        n_steps = int(round(duration / dt))
    n_steps = int(n_steps)
    if n_steps < 1:
        raise ValueError(f"simulate: n_steps = {n_steps!r}: must be >= 1")
    t_start = solver.time
    if solver.step_count == 0 and solver.last_body is None:
        solver.reset(motion(t_start))
    step = (stepper or solver).step
    out = _Collector(n_steps, cfg.n_modes)
    gust_col = np.zeros(n_steps) if gust is not None else None
    bar = None
    if progress:
        from tqdm import tqdm

        from .aero.substep import cache_is_warm

        bar = tqdm(total=n_steps, unit="step", leave=False, dynamic_ncols=True)
        if not cache_is_warm():
            bar.set_description_str("compiling the solver (first run only, about a minute)")
    try:
        for k in range(1, n_steps + 1):
            t_end = t_start + k * dt
            body = motion(t_end)
            if gust is None:
                loads = step(body, dt)
            else:
                w = gust(t_end)
                loads = step(body, dt, gust=w)
                gust_col[k - 1] = w
            out.add(body, loads)
            if callback is not None:
                callback(k, body, loads)
            if bar is not None and (k % 50 == 0 or k == n_steps or k == 1):
                if k == 1:
                    bar.set_description_str("")
                bar.update(k - bar.n)
    finally:
        if bar is not None:
            bar.close()
    columns = out.columns()
    if gust_col is not None:
        columns["gust"] = gust_col[: len(columns["t"])]
    return History(columns, cfg)
