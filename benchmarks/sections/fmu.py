"""The FMU path (fmpy ``FMU2Slave``) against a direct ``AeroSolver.step``, on the reference case."""

from __future__ import annotations

import tempfile
import time
from pathlib import Path

from ldvm_cosim import AeroSolver, SolverConfig

from ..workloads import REFERENCE_STEPS, reference_config, reference_kinematics

NAME = "fmu"
LABEL = "FMU overhead"
TITLE = "FMU path against a direct step"

_INPUTS = ("alpha", "alpha_dot", "h", "h_dot", "beta", "beta_dot")


def fmu_overhead(tmp: Path) -> dict:
    """The reference case stepped through the FMU (built in ``tmp``) and directly, in one run, in
    lockstep; the best of 3 runs after a warm-up, and the FMU's overhead."""
    from ldvm_cosim.fmu import build_fmu
    from ldvm_cosim.fmu.drive import SlaveSession

    motion = reference_kinematics().motion()
    dt = reference_config().dt
    n = REFERENCE_STEPS
    fmu = build_fmu(tmp / "LdvmAero.fmu")
    states = [motion(k * dt) for k in range(n + 1)]

    def lockstep():
        """Both paths step by step in turn, each step timed: both see the same machine load at the
        same moment (this shared machine's load changes within seconds)."""
        solver = AeroSolver(SolverConfig(pivot=1 / 3, lesp_crit=0.19, dt=dt))
        solver.reset(states[0])
        with SlaveSession(fmu, parameters=dict(pivot=1 / 3, lesp_crit=0.19, lev_shedding=True, dt=dt),
                          logging_on=False) as s:
            s.initialise(0.0, **{k: getattr(states[0], k) for k in _INPUTS})
            t_d = t_f = 0.0
            for b in states[1:]:
                t0 = time.perf_counter()
                solver.step(b, dt)
                t1 = time.perf_counter()
                s.step(dt, **{k: getattr(b, k) for k in _INPUTS})
                t_f += time.perf_counter() - t1
                t_d += t1 - t0
        return t_d, t_f

    lockstep()  # warm-up
    t_direct, t_fmu = zip(*(lockstep() for _ in range(3)))
    return {"steps": n, "direct_s": min(t_direct), "fmu_s": min(t_fmu), "overhead": min(t_fmu) / min(t_direct) - 1.0}


def measure(quick: bool, results: dict) -> dict:
    """The lockstep comparison (``fmu``)."""
    with tempfile.TemporaryDirectory() as d:
        return {"fmu": fmu_overhead(Path(d))}


def describe(results: dict) -> list | None:
    """One paragraph; None when never measured."""
    if "fmu" not in results:
        return None
    f = results["fmu"]
    return [f"Reference case, {f['steps']} communication steps of one solver step each, fmpy `FMU2Slave` "
            f"(set 6 inputs, doStep) against `AeroSolver.step`, run in lockstep (each step of the direct "
            f"solver, then the FMU's, each timed; the best of 3 runs): direct {f['direct_s']:.3f} s, FMU {f['fmu_s']:.3f} s, "
            f"overhead **{100 * f['overhead']:.1f} %** (target ≤ 5 %)."]
