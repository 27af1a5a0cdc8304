"""What modal camber costs a step: the ratio of a step's time with modes to a rigid foil's, same wake.

Two solvers take the same heaving and pitching motion, one with two camber modes moving by 1e-4
(so both wakes hold the same number of vortices). At each wake size a block of ``--block`` steps is
timed again and again from the same saved state (``set_state``), the solvers in alternation, by the
process's CPU time (time while another process has the core is not counted), and the fastest
repetition of each is kept (the machine is shared and noisy). A second rigid solver is timed the
same way as a control: its ratio to the first is the measurement's own scatter.
``python benchmarks/modes_overhead.py [--sizes 100 300 1000] [--reps 15]``.
"""

from __future__ import annotations

import argparse
import math
import time

from ldvm_cosim import AeroSolver, BodyState, SolverConfig

DT = 0.015
MODES = ({"kind": "chebyshev", "n": 2}, {"kind": "beam", "n": 1, "support": "clamped_le"})


def body(t: float, modal: bool) -> BodyState:
    """The motion at time t (with the two modal coordinates when ``modal``)."""
    a, ad = 0.05 * math.sin(t), 0.05 * math.cos(t)
    h, hd = 0.1 * math.sin(t + 0.5), 0.1 * math.cos(t + 0.5)
    if not modal:
        return BodyState(a, ad, h, hd)
    q = (1e-4 * math.sin(2 * t), 1e-4 * math.cos(2 * t))
    qd = (2e-4 * math.cos(2 * t), -2e-4 * math.sin(2 * t))
    return BodyState(a, ad, h, hd, q=q, q_dot=qd)


def _block(solver, blob, modal, k0, n):
    solver.set_state(blob)
    states = [body((k0 + i) * DT, modal) for i in range(1, n + 1)]  # made outside the timing
    t0 = time.process_time()
    for b in states:
        solver.step(b, DT)
    return (time.process_time() - t0) / n


def measure(sizes=(100, 300, 1000), block: int = 40, reps: int = 15):
    """(free vortices, rigid ms/step, modal ms/step, ratio modal/rigid, ratio of the control rigid
    solver to the rigid one) at each wake size."""
    solvers = [(AeroSolver(SolverConfig(dt=DT)), False), (AeroSolver(SolverConfig(dt=DT, modes=MODES)), True),
               (AeroSolver(SolverConfig(dt=DT)), False)]
    out = []
    k = 0
    for size in sizes:
        while k < size:
            k += 1
            for s, m in solvers:
                s.step(body(k * DT, m), DT)
        assert len({len(s.wake.x) for s, _ in solvers}) == 1
        blobs = [s.get_state() for s, _ in solvers]
        best = [math.inf] * 3
        for rep in range(reps):
            order = (0, 1, 2) if rep % 2 == 0 else (2, 1, 0)
            for which in order:
                s, m = solvers[which]
                best[which] = min(best[which], _block(s, blobs[which], m, k, block))
        for (s, _), blob in zip(solvers, blobs):
            s.set_state(blob)
        out.append((len(solvers[0][0].wake.x), best[0] * 1e3, best[1] * 1e3, best[1] / best[0], best[2] / best[0]))
    return out


if __name__ == "__main__":
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sizes", type=int, nargs="+", default=[100, 300, 1000])
    ap.add_argument("--block", type=int, default=40)
    ap.add_argument("--reps", type=int, default=15)
    args = ap.parse_args()
    for n, r, m, ratio, control in measure(args.sizes, args.block, args.reps):
        print(f"{n:5d} free vortices: rigid {r:.3f} ms/step, two modes {m:.3f} ms/step, ratio {ratio:.3f} "
              f"(control: rigid/rigid {control:.3f})")
