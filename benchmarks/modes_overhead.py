"""What modal camber costs a step: the ratio of a step's time with modes to a rigid foil's, same wake.

Two solvers take the same heaving and pitching motion (one with two camber modes moving by 1e-4,
so that both wakes have the same number of vortices at every step), stepped in alternation so
that the machine's noise falls on both alike; the per-step times are summed over the steps after
``--warm`` and their ratio printed. ``python benchmarks/modes_overhead.py [--steps N] [--warm W]``.
"""

from __future__ import annotations

import argparse
import math
import time

from ldvm_cosim import AeroSolver, BodyState, SolverConfig


def body(t: float, modal: bool) -> BodyState:
    a, ad = 0.05 * math.sin(t), 0.05 * math.cos(t)
    h, hd = 0.1 * math.sin(t + 0.5), 0.1 * math.cos(t + 0.5)
    if not modal:
        return BodyState(a, ad, h, hd)
    q = (1e-4 * math.sin(2 * t), 1e-4 * math.cos(2 * t))
    qd = (2e-4 * math.cos(2 * t), -2e-4 * math.sin(2 * t))
    return BodyState(a, ad, h, hd, q=q, q_dot=qd)


def measure(steps: int = 1200, warm: int = 100, dt: float = 0.015) -> dict:
    """Summed step times [s] of the rigid and the modal solver after ``warm`` steps, and their ratio,
    also by wake size (windows of 300 steps)."""
    rigid = AeroSolver(SolverConfig(dt=dt))
    modal = AeroSolver(SolverConfig(dt=dt, modes=({"kind": "chebyshev", "n": 2},
                                                  {"kind": "beam", "n": 1, "support": "clamped_le"})))
    tr = tm = 0.0
    windows = []
    wr = wm = 0.0
    for k in range(1, steps + 1):
        t = k * dt
        b_r, b_m = body(t, False), body(t, True)
        order = (0, 1) if k % 2 else (1, 0)
        for which in order:
            t0 = time.perf_counter()
            if which == 0:
                rigid.step(b_r, dt)
            else:
                modal.step(b_m, dt)
            elapsed = time.perf_counter() - t0
            if k > warm:
                if which == 0:
                    tr += elapsed
                    wr += elapsed
                else:
                    tm += elapsed
                    wm += elapsed
        if k > warm and (k - warm) % 300 == 0:
            windows.append((len(rigid.wake.x), wm / wr))
            wr = wm = 0.0
    assert len(rigid.wake.x) == len(modal.wake.x)
    return {"rigid": tr, "modal": tm, "ratio": tm / tr, "windows": windows, "steps": steps - warm}


if __name__ == "__main__":
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--steps", type=int, default=1200)
    ap.add_argument("--warm", type=int, default=100)
    args = ap.parse_args()
    r = measure(args.steps, args.warm)
    print(f"{r['steps']} steps: rigid {r['rigid'] / r['steps'] * 1e3:.3f} ms/step, two modes "
          f"{r['modal'] / r['steps'] * 1e3:.3f} ms/step, ratio {r['ratio']:.3f}")
    for n, ratio in r["windows"]:
        print(f"  window ending with {n} free vortices: ratio {ratio:.3f}")
