"""How the benchmarks measure: the best of repeated timings, and the peak memory of a fresh process.

Timings on a shared machine are noisy; the minimum of several repeats is the least disturbed one.
"""

from __future__ import annotations

import math
import subprocess
import sys
import time
from pathlib import Path

__all__ = ["ROOT", "best_of", "peak_memory_mb"]

ROOT = Path(__file__).resolve().parent.parent
"""The repository: the working directory of the child processes (they import ``benchmarks`` from it)."""


def best_of(fn, repeat: int) -> float:
    """The shortest wall time [s] of ``repeat`` calls of ``fn()``.

    Parameters
    ----------
    fn : callable
        Called with no arguments.
    repeat : int
        Number of calls.

    Returns
    -------
    float
        The best time, in seconds (inf when ``repeat`` is 0).
    """
    best = math.inf
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - t0)
    return best


def peak_memory_mb(code: str) -> float:
    """Peak resident memory [MB] of ``code`` run in a fresh interpreter: VmHWM of its own address space.

    (Not ``ru_maxrss``: Linux carries that over from the forking parent through exec, so a child of
    a large benchmark process would report the parent's memory.)

    Parameters
    ----------
    code : str
        Python source, run with ``python -c`` from the repository root.

    Returns
    -------
    float
        The child's VmHWM, in MB (MiB).
    """
    probe = ("\nfor line in open('/proc/self/status'):\n    if line.startswith('VmHWM:'):\n"
             "        print(int(line.split()[1]))")
    r = subprocess.run([sys.executable, "-c", code + probe], check=True, capture_output=True, text=True,
                       cwd=str(ROOT))
    return int(r.stdout.strip().splitlines()[-1]) / 1024.0
