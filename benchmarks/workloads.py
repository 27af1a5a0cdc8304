"""What the benchmarks run: the reference case, synthetic wakes and steps of the solver on them.

The reference case is a heaving and pitching flat plate shedding LEVs (h0/c = 0.75, pitch amplitude
15°, ψ = 90°, St = 0.27, pivot c/3, LESP_crit = 0.19), 5 cycles at 388 steps per cycle; several
sections time it, and the threading-layer children import it from here.
"""

from __future__ import annotations

import math
import tempfile
import time
from dataclasses import replace
from pathlib import Path

import numpy as np

from ldvm_cosim import AeroSolver, SolverConfig
from ldvm_cosim.motion import anderson
from ldvm_cosim.simulate import simulate
from ldvm_cosim.aero.wake import LEV, TEV, Wake

from .measure import best_of

__all__ = ["REFERENCE", "STEPS_PER_CYCLE", "REFERENCE_STEPS", "reference_kinematics", "reference_config",
           "reference_case", "wake_of", "synthetic_wake", "time_per_step"]

REFERENCE = dict(h0=0.75, alpha0=math.radians(15), psi=math.radians(90), strouhal=0.27)
"""The reference kinematics (Anderson et al.'s parameters, θ0 read as the pitch amplitude)."""

STEPS_PER_CYCLE = 388
REFERENCE_STEPS = 5 * STEPS_PER_CYCLE - 1


def reference_kinematics():
    """The reference case's :func:`~ldvm_cosim.motion.anderson` kinematics."""
    return anderson(**REFERENCE, reading="pitch_amplitude", strouhal_basis="heave")


def reference_config(wake: dict | None = None) -> SolverConfig:
    """The reference case's solver configuration; ``wake``: WakeManagement fields, or None to keep
    every vortex."""
    kin = reference_kinematics()
    cfg = SolverConfig(pivot=1 / 3, lesp_crit=0.19, dt=2 * math.pi / kin.omega / STEPS_PER_CYCLE)
    if wake is not None:
        from ldvm_cosim import WakeManagement

        cfg = cfg.replace(wake=WakeManagement(**wake))
    return cfg


def reference_case(record: bool, snapshot_every: int = 10, wake: dict | None = None):
    """One run of the reference case.

    Parameters
    ----------
    record : bool
        Step it through the MCAP :class:`~ldvm_cosim.recording.Recorder` (to a temporary file).
    snapshot_every : int
        The recorder's wake snapshot interval [steps].
    wake : dict, optional
        WakeManagement fields; None keeps every vortex.

    Returns
    -------
    tuple
        (wall time [s], the run's history).
    """
    motion = reference_kinematics().motion()
    cfg = reference_config(wake)
    if not record:
        t0 = time.perf_counter()
        h = simulate(cfg, motion, n_steps=REFERENCE_STEPS)
        return time.perf_counter() - t0, h
    from ldvm_cosim.recording import Recorder

    with tempfile.TemporaryDirectory() as d:
        solver = AeroSolver(cfg)
        t0 = time.perf_counter()
        with Recorder(solver, Path(d) / "ref.mcap", snapshot_every=snapshot_every) as rec:
            h = simulate(None, motion, n_steps=REFERENCE_STEPS, solver=solver, stepper=rec)
        return time.perf_counter() - t0, h


def wake_of(x, z, g, rng) -> Wake:
    """A wake of free vortices at (x, z) with circulations g; a fifth of them (at random) LEVs."""
    n = x.shape[0]
    kind = np.where(rng.random(n) < 0.2, LEV, TEV).astype(np.int8)
    nan = np.full(n, np.nan)
    return Wake(x, z, g, kind, np.zeros(n), nan, nan)


def synthetic_wake(n: int, rng) -> Wake:
    """``n`` random vortices 1 to 31 chords behind the plate, about half a chord across."""
    x = 1.0 + 30.0 * rng.random(n)
    z = 0.5 * rng.standard_normal(n)
    g = 0.01 * rng.standard_normal(n)
    return wake_of(x, z, g, rng)


def time_per_step(wake: Wake, n_steps: int, repeat: int, **config) -> float:
    """Seconds per solver step (reference kinematics) starting from ``wake`` injected after one step.

    Parameters
    ----------
    wake : Wake
        The free vortices to start from.
    n_steps : int
        Steps per timed run.
    repeat : int
        Timed runs (the best is kept), after one untimed run.
    **config
        Extra SolverConfig fields.

    Returns
    -------
    float
        The best run's time per step [s].
    """
    motion = reference_kinematics().motion()
    solver = AeroSolver(SolverConfig(pivot=1 / 3, lesp_crit=0.19, **config))
    solver.reset(motion(0.0))
    solver.step(motion(0.015), 0.015)
    solver._st = replace(solver._st, wake=wake)  # benchmark only: inject a wake
    blob = solver.get_state()

    def run():
        solver.set_state(blob)
        for j in range(n_steps):
            solver.step(motion(0.015 * (2 + j)), 0.015)

    run()
    return best_of(run, repeat) / n_steps
