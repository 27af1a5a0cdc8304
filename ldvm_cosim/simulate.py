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

__all__ = ["History", "simulate", "INPUT_FIELDS", "LOAD_FIELDS"]

INPUT_FIELDS = ("alpha", "alpha_dot", "h", "h_dot", "beta", "beta_dot")
LOAD_FIELDS = tuple(f for f in Loads.field_names() if f not in ("time", "step"))


@dataclass
class History(TimeSeries):
    """Time histories of a run: ``columns[name]`` is a float64 array per step (``t`` first).

    Columns: t, the inputs (alpha, alpha_dot, h, h_dot, beta, beta_dot) and every field of
    :class:`~ldvm_cosim.aero.state.Loads`. Access as ``hist["cl"]`` or ``hist.cl``.
    """

    config: SolverConfig | None = None
    meta: dict = field(default_factory=dict)


class _Collector:
    def __init__(self, n):
        self.n = n
        self.cols = {name: np.empty(n) for name in ("t", *INPUT_FIELDS, *LOAD_FIELDS)}
        self.k = 0

    def add(self, body: BodyState, loads: Loads):
        k, c = self.k, self.cols
        c["t"][k] = loads.time
        for name in INPUT_FIELDS:
            c[name][k] = getattr(body, name)
        for name in LOAD_FIELDS:
            c[name][k] = float(getattr(loads, name))
        self.k += 1

    def columns(self):
        return {k: v[: self.k] for k, v in self.cols.items()}


def simulate(config: SolverConfig | None, motion: Callable[[float], BodyState], duration: float | None = None,
             n_steps: int | None = None, dt: float | None = None, solver=None, stepper=None,
             progress: bool = False, callback: Callable[[int, BodyState, Loads], None] | None = None) -> History:
    """Run ``motion`` through the solver and return the time histories.

    * ``config`` — a :class:`SolverConfig` (ignored when ``solver`` is given).
    * ``motion`` — callable ``t -> BodyState`` (see :mod:`ldvm_cosim.motion`).
    * ``duration`` or ``n_steps`` — how long; ``dt`` — the step (default ``config.dt``).
    * ``solver`` — an existing :class:`AeroSolver` to continue; ``stepper`` — an object with
      ``step(body, dt)`` wrapping that solver (a Recorder), used instead of ``solver.step``.
    * ``progress`` — show a progress bar; ``callback(k, body, loads)`` after every step.

    The step k (1-based) ends at t = t_start + k·dt, where t_start is the solver's time at the start.
    A fresh solver is first told the body state at t_start (``reset(motion(t_start))``).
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
    out = _Collector(n_steps)
    bar = None
    if progress:
        from tqdm import tqdm

        from .aero.substep import cache_is_warm

        bar = tqdm(total=n_steps, unit="step", leave=False, dynamic_ncols=True)
        if not cache_is_warm():
            bar.set_description_str("compiling the solver (first run only, 15–20 s)")
    try:
        for k in range(1, n_steps + 1):
            body = motion(t_start + k * dt)
            loads = step(body, dt)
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
    return History(out.columns(), cfg)
