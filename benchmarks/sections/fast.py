"""Fast summation: the FMM far field with the exact Vatistas near field, against direct summation."""

from __future__ import annotations

import numpy as np

from ..markdown import Table
from ..measure import best_of
from ..workloads import time_per_step, wake_of

NAME = "fast"
LABEL = "fast summation"
TITLE = "Fast summation (FMM far field, exact Vatistas near field)"

CASES = [(5000, 30.0), (50000, 300.0), (50000, 30.0)]
"""(vortices, wake length in chords): a realistic growth (same density), then a 10× denser wake."""


def bench_fast_summation(cases) -> list[dict]:
    """Wake self-induction, direct (compiled) vs FMM with the exact near-field core, on synthetic wakes
    of n vortices along ``length`` chords; and whole solver steps with fast summation on.

    A real wake's density is set by the shedding (one TEV per U dt), so a wake of 10× the vortices is
    10× longer: (5000, 30) → (50000, 300) is the realistic growth. The fixed-length row (50000, 30) is
    10× denser: its exact near field (pairs within 20 cores) grows with N², not N.
    """
    from ldvm_cosim.aero.fastsum import fmm_self_induced_velocity
    from ldvm_cosim.aero.kernels import self_induced_velocity

    rng = np.random.default_rng(2)
    rows = []
    for n, length in cases:
        s = rng.random(n) * length
        x = s + 0.05 * rng.standard_normal(n)
        z = 0.5 * np.sin(s) + 0.05 * rng.standard_normal(n)
        g = 0.01 * rng.standard_normal(n)
        fmm_self_induced_velocity(x[:100], z[:100], g[:100], 0.02)
        ud, wd = self_induced_velocity(x, z, g, 0.02**4)
        t_d = best_of(lambda: self_induced_velocity(x, z, g, 0.02**4), 2)
        u, w = fmm_self_induced_velocity(x, z, g, 0.02)
        t_f = best_of(lambda: fmm_self_induced_velocity(x, z, g, 0.02), 2)
        err = max(np.abs(u - ud).max(), np.abs(w - wd).max()) / max(np.abs(ud).max(), np.abs(wd).max())
        t_s = time_per_step(wake_of(x + 1.0, z, g, rng), 3, 2, fast_summation=2000)  # whole steps, FMM on
        rows.append({"n": n, "length": length, "direct_s": t_d, "fmm_s": t_f, "step_s": t_s, "rel_err": float(err)})
    return rows


def measure(quick: bool, results: dict) -> dict:
    """The comparison on :data:`CASES` (``fast``)."""
    return {"fast": bench_fast_summation(CASES)}


def describe(results: dict) -> list | None:
    """The table and, with two rows or more, the growth from the first to the second; None when never measured."""
    if "fast" not in results:
        return None
    rows = results["fast"]
    blocks = ["Synthetic wakes of n vortices along L chords (a real wake's density is fixed by the shedding, "
              "so 10× the vortices is 10× the length; the last row is 10× denser). Wake self-induction, "
              "and a whole solver step with `fast_summation=2000`:",
              Table(["vortices", "L [chords]", "direct (compiled)", "FMM", "max relative difference",
                     "solver step, FMM"],
                    [[f"{q['n']}", f"{q['length']:g}", f"{1e3 * q['direct_s']:.1f} ms", f"{1e3 * q['fmm_s']:.1f} ms",
                      f"{q['rel_err']:.1e}", f"{1e3 * q['step_s']:.1f} ms"] for q in rows])]
    if len(rows) >= 2:
        a, b = rows[0], rows[1]
        blocks.append(f"From {a['n']} to {b['n']} vortices at the same density, the FMM time grows "
                      f"{b['fmm_s'] / a['fmm_s']:.1f}× and the solver step {b['step_s'] / a['step_s']:.1f}× "
                      f"(target ≤ 15×); direct summation grows {b['direct_s'] / a['direct_s']:.0f}×.")
    return blocks
