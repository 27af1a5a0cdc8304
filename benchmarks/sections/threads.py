"""numba's threading layers: the parallel wake pass and the whole reference case under each.

Each layer runs in its own child process, one after the other: a process keeps the layer it
started with.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import textwrap

from ..markdown import Bullets, Table
from ..measure import ROOT

NAME = "threads"
LABEL = "threading layers"
TITLE = "Threading layers"

LAYERS = ("omp", "tbb", "workqueue")

_CHILD = textwrap.dedent("""
    import json, sys, time
    import numpy as np, numba
    from ldvm_cosim.aero.kernels import _induce_parallel
    rng = np.random.default_rng(0)
    rows = []
    for n in (300, 1000, 3000):
        x, z, g = 10 * rng.random(n), rng.random(n), 0.01 * rng.random(n)
        c4 = np.full(n, 0.02**4)
        u, w = np.empty(n), np.empty(n)
        _induce_parallel(x, z, x, z, g, c4, u, w)
        best = 1e9
        for _ in range(200 if n < 3000 else 30):
            t0 = time.perf_counter(); _induce_parallel(x, z, x, z, g, c4, u, w); best = min(best, time.perf_counter() - t0)
        rows.append({"n": n, "s": best})
    from benchmarks.workloads import reference_case as ref
    ref(False)
    whole = min(ref(False)[0] for _ in range(2))
    print(json.dumps({"layer": numba.threading_layer(), "rows": rows, "reference_s": whole}))
""")


def bench_threading_layers(layers=LAYERS) -> list[dict]:
    """One result per layer: the pass's best time per wake size (``rows``) and the reference case's
    best wall time (``reference_s``), or ``error`` when the layer is not available."""
    out = []
    for layer in layers:
        env = dict(os.environ, NUMBA_THREADING_LAYER=layer)
        r = subprocess.run([sys.executable, "-c", _CHILD], env=env, capture_output=True, text=True, cwd=str(ROOT))
        if r.returncode != 0:
            out.append({"layer": layer, "error": r.stderr.strip().splitlines()[-1] if r.stderr.strip() else "failed"})
            continue
        out.append(json.loads(r.stdout.strip().splitlines()[-1]))
    return out


def measure(quick: bool, results: dict) -> dict:
    """Every layer (``threads``)."""
    return {"threads": bench_threading_layers()}


def describe(results: dict) -> list | None:
    """A table of the layers that ran, and the ones that could not; None when never measured."""
    if "threads" not in results:
        return None
    blocks = ["The parallel wake pass (all pairs, wake on itself) and the whole reference case under each of "
              "numba's threading layers, one child process per layer, run one after the other "
              "(`NUMBA_THREADING_LAYER=omp|tbb|workqueue`). The package leaves the choice to numba (TBB when "
              "installed): GNU OpenMP is not fork-safe, and the gain on a whole run is small."]
    ok = [t for t in results["threads"] if "rows" in t]
    if ok:
        ns = [q["n"] for q in ok[0]["rows"]]
        blocks.append(Table(["layer", *(f"{n} vortices" for n in ns), "reference case"],
                            [[t["layer"], *(f"{1e6 * q['s']:.0f} µs ({q['n']**2 / q['s']:.2e} pairs/s)"
                                            for q in t["rows"]), f"{t['reference_s']:.2f} s"] for t in ok]))
    missing = [f"{t['layer']}: not available here ({t['error']})" for t in results["threads"] if "error" in t]
    if missing:
        blocks.append(Bullets(missing))
    return blocks
