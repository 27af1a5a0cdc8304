"""The induction kernel (vortex–vortex, Vatistas core) over all pairs: numba against plain numpy,
and the shipped vector width against the compiler's default."""

from __future__ import annotations

import math

import numpy as np

from ldvm_cosim.aero.kernels import induced_velocity, induced_velocity_numpy

from ..markdown import Table
from ..measure import best_of

NAME = "kernel"
LABEL = "kernel"
TITLE = "Induction kernel (vortex–vortex, Vatistas core), all pairs"


def bench_kernel(sizes, repeat: int) -> list[dict]:
    """Both kernels on ``sizes`` random vortices (all pairs), warm, the best of ``repeat``
    interleaved rounds; numpy only up to 5,000 vortices (its N×N temporaries)."""
    rows = []
    rng = np.random.default_rng(0)
    for n in sizes:
        x, z = rng.random(n) * 20, rng.random(n)
        g, c4 = rng.standard_normal(n) * 0.01, np.full(n, 0.02**4)
        induced_velocity(x, z, x, z, g, c4)  # compile / warm
        t_nb = t_np = math.inf
        for _ in range(repeat):  # interleaved, so that both see the same machine load
            t_nb = min(t_nb, best_of(lambda: induced_velocity(x, z, x, z, g, c4), 3 if n <= 5000 else 1))
            if n <= 5000:
                t_np = min(t_np, best_of(lambda: induced_velocity_numpy(x, z, x, z, g, c4), 1))
        t_np = t_np if n <= 5000 else math.nan
        rows.append({"n": n, "pairs": n * n, "numba_s": t_nb, "numba_rate": n * n / t_nb,
                     "numpy_s": t_np, "numpy_rate": n * n / t_np if t_np == t_np else math.nan,
                     "ratio": t_np / t_nb if t_np == t_np else math.nan})
    return rows


def _block_at_default_width():
    """The block kernel compiled without its wide-vector request (the compiler's default width):
    the same code object with the request swapped for an intrinsic that emits nothing."""
    import types as pytypes

    import numba as nb
    from numba import types as nbtypes
    from numba.extending import intrinsic

    from ldvm_cosim.aero import kernels

    @intrinsic
    def no_request(typingctx):
        return nbtypes.none(), lambda context, builder, signature, args: context.get_dummy_value()

    py = kernels._block.py_func
    glb = dict(py.__globals__, _prefer_wide_vectors=no_request)
    return nb.njit(fastmath=kernels._FASTMATH, error_model="numpy")(
        pytypes.FunctionType(py.__code__, glb, py.__name__, py.__defaults__, py.__closure__))


def bench_vector_width(n_sources: int = 20000, repeat: int = 20) -> dict:
    """One thread, one block of 64 targets against ``n_sources`` sources: the kernel as shipped
    (widest vectors) against the same code at the compiler's default width, in one run."""
    from ldvm_cosim.aero.kernels import BLOCK, _block

    rng = np.random.default_rng(2)
    tx, tz = rng.random(BLOCK), rng.random(BLOCK)
    sx, sz, sg = rng.random(n_sources), rng.random(n_sources), 0.01 * rng.random(n_sources)
    c4 = np.full(n_sources, 0.02**4)
    kernels = {"wide": _block, "default": _block_at_default_width()}
    outputs = {}
    for name, fn in kernels.items():
        u, w = np.empty(BLOCK), np.empty(BLOCK)
        fn(tx, tz, sx, sz, sg, c4, u, w)
        outputs[name] = (u, w)
    best = {name: math.inf for name in kernels}
    for _ in range(repeat):  # interleaved, so that both see the same machine load
        for name, fn in kernels.items():
            u, w = outputs[name]
            best[name] = min(best[name], best_of(lambda: fn(tx, tz, sx, sz, sg, c4, u, w), 3))
    same = all(np.array_equal(a, b) for a, b in zip(outputs["wide"], outputs["default"]))
    return {"wide_rate": BLOCK * n_sources / best["wide"], "default_rate": BLOCK * n_sources / best["default"],
            "bitwise_equal": bool(same), "n_sources": n_sources}


def measure(quick: bool, results: dict) -> dict:
    """The kernel table (``kernel``) and the vector-width comparison (``vector_width``)."""
    return {"kernel": bench_kernel([1000, 5000, 20000] if quick else [1000, 5000, 20000, 50000], 5),
            "vector_width": bench_vector_width()}


def describe(results: dict) -> list | None:
    """The kernel table and the vector-width paragraph; None when the kernel was never measured."""
    if "kernel" not in results:
        return None
    blocks = ["Both kernels warm, the best of 5 interleaved rounds (the numpy kernel's first call at 5,000 "
              "vortices takes about 6× its warm time: its N×N temporaries fault their pages in; earlier "
              "versions of this table timed those first calls, and overstated the ratio 4–7×).",
              Table(["vortices", "pairs", "numba time", "numba rate (pairs/s)", "numpy rate (pairs/s)",
                     "numba / numpy"],
                    [[f"{k['n']}", f"{k['pairs']:.2e}", f"{1e3 * k['numba_s']:.2f} ms", f"{k['numba_rate']:.3e}",
                      f"{k['numpy_rate']:.3e}", f"{k['ratio']:.1f}"] for k in results["kernel"]])]
    vw = results.get("vector_width")
    if vw:
        blocks.append(f"Vector width, one thread, one block of 64 targets × {vw['n_sources']} sources: the kernel as "
                      f"shipped (it asks for the CPU's widest vectors) {vw['wide_rate']:.3e} pairs/s, the same code at "
                      f"the compiler's default width {vw['default_rate']:.3e} pairs/s: "
                      f"**{vw['wide_rate'] / vw['default_rate']:.2f}×**; the two give "
                      f"{'the same bits' if vw['bitwise_equal'] else 'DIFFERENT bits'}.")
    return blocks
