"""Time per solver step against the number of free vortices (synthetic wakes)."""

from __future__ import annotations

import numpy as np

from ..markdown import Table
from ..workloads import synthetic_wake, time_per_step

NAME = "steps"
LABEL = "step vs wake size"
TITLE = "Time per step against the number of free vortices"


def bench_step_vs_wake(sizes, n_steps: int) -> list[dict]:
    """Milliseconds per step of the reference kinematics from a synthetic wake of each size."""
    rng = np.random.default_rng(1)
    return [{"n": n, "step_ms": 1e3 * time_per_step(synthetic_wake(n, rng), n_steps, 5 if n <= 5000 else 1)}
            for n in sizes]


def measure(quick: bool, results: dict) -> dict:
    """The step times (``steps``)."""
    sizes = [100, 1000, 5000, 20000] if quick else [100, 1000, 5000, 20000, 50000]
    return {"steps": bench_step_vs_wake(sizes, 5 if quick else 10)}


def describe(results: dict) -> list | None:
    """The step-time table; None when never measured."""
    if "steps" not in results:
        return None
    return ["Heaving and pitching foil (reference kinematics) with a synthetic wake of the given size.",
            Table(["free vortices", "ms per step"], [[f"{s['n']}", f"{s['step_ms']:.3f}"] for s in results["steps"]])]
