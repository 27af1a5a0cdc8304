"""Why the wake's self-induction visits every ordered pair: a symmetric pass measured against it.

A symmetric pass evaluates each unordered pair once and applies Newton's third law: half the
kernel evaluations. This script is that pass, written as the package's kernel is (blocks of 64,
the same Newton 1/√q, the widest vectors, a deterministic order of summation: the reactions onto
each source block are reduced by a fixed tree), and times it against the shipped all-pairs pass on
one thread, interleaved in one run:

    NUMBA_NUM_THREADS=1 python benchmarks/symmetric_pass.py

Measured 2026-12-13 on the project's machine (AVX-512), two runs: 0.98–1.04× the all-pairs pass for 700 to
5,000 vortices. The reactions cannot be accumulated in vector lanes without a reduction per source,
and that reduction costs what the halved kernel saves; the all-pairs pass stays.
"""

from __future__ import annotations

import time

import numba as nb
import numpy as np

from ldvm_cosim.aero.kernels import BLOCK, INV_2PI, _FASTMATH, _TINY, _block, _prefer_wide_vectors, _rsqrt, induced_velocity


@nb.njit(fastmath=_FASTMATH, error_model="numpy")
def _tile(xa, za, ga, xb, zb, gb, c4, ua, wa, ru, rw, tu, tw):
    """Targets of block A from the sources of block B (vectorised over A), and the reactions onto
    B: each source's 64 reaction terms are summed by a fixed tree (8 lanes, then 8 → 1)."""
    _prefer_wide_vectors()
    na = xa.shape[0]
    for j in range(xb.shape[0]):
        xj, zj, gj = xb[j], zb[j], gb[j]
        for i in range(na):
            dx = xa[i] - xj
            dz = za[i] - zj
            r2 = dx * dx + dz * dz
            k = _rsqrt(r2 * r2 + c4)
            f = gj * k
            ua[i] += f * dz
            wa[i] -= f * dx
            h = ga[i] * k
            tu[i] = h * dz
            tw[i] = h * dx
        for i in range(na, BLOCK):
            tu[i] = 0.0
            tw[i] = 0.0
        for i in range(8):
            tu[64 + i] = ((tu[i] + tu[i + 8]) + (tu[i + 16] + tu[i + 24])) + ((tu[i + 32] + tu[i + 40]) + (tu[i + 48] + tu[i + 56]))
            tw[64 + i] = ((tw[i] + tw[i + 8]) + (tw[i + 16] + tw[i + 24])) + ((tw[i + 32] + tw[i + 40]) + (tw[i + 48] + tw[i + 56]))
        ru[j] -= ((tu[64] + tu[65]) + (tu[66] + tu[67])) + ((tu[68] + tu[69]) + (tu[70] + tu[71]))
        rw[j] += ((tw[64] + tw[65]) + (tw[66] + tw[67])) + ((tw[68] + tw[69]) + (tw[70] + tw[71]))


@nb.njit
def _block_row(row, x, z, g, c4, u, w, reactions, tu, tw, u_diag, w_diag):
    """One block row: the block on itself (the shipped kernel, every ordered pair; already scaled by
    1/2π), then the blocks after it, each pair once."""
    n = x.shape[0]
    a, e = row * BLOCK, min(n, (row + 1) * BLOCK)
    _block(x[a:e], z[a:e], x[a:e], z[a:e], g[a:e], np.full(e - a, c4 - _TINY), u_diag[a:e], w_diag[a:e])
    for col in range(row + 1, (n + BLOCK - 1) // BLOCK):
        b, f = col * BLOCK, min(n, (col + 1) * BLOCK)
        _tile(x[a:e], z[a:e], g[a:e], x[b:f], z[b:f], g[b:f], c4, u[a:e], w[a:e],
              reactions[row, 0, b:f], reactions[row, 1, b:f], tu, tw)


@nb.njit(parallel=True)
def symmetric_self_induced_velocity(x, z, g, core4):
    """The wake on itself, each unordered pair once; rows folded (k with T−1−k) for balance."""
    n = x.shape[0]
    t = (n + BLOCK - 1) // BLOCK
    c4 = core4 + _TINY
    reactions = np.zeros((t, 2, n))
    u_row, w_row = np.zeros(n), np.zeros(n)
    u_diag, w_diag = np.empty(n), np.empty(n)
    for k in nb.prange((t + 1) // 2):
        tu, tw = np.empty(72), np.empty(72)
        _block_row(k, x, z, g, c4, u_row, w_row, reactions, tu, tw, u_diag, w_diag)
        if t - 1 - k != k:
            _block_row(t - 1 - k, x, z, g, c4, u_row, w_row, reactions, tu, tw, u_diag, w_diag)
    u, w = np.empty(n), np.empty(n)
    for j in nb.prange(n):
        su, sw = u_row[j], w_row[j]
        for row in range(j // BLOCK):
            su += reactions[row, 0, j]
            sw += reactions[row, 1, j]
        u[j], w[j] = su * INV_2PI + u_diag[j], sw * INV_2PI + w_diag[j]
    return u, w


def main():
    rng = np.random.default_rng(0)
    core4 = 0.02**4
    print("| vortices | symmetric | all pairs (shipped) | all pairs / symmetric | max relative difference |")
    print("|---|---|---|---|---|")
    for n in (700, 1400, 2800, 5000):
        x, z, g = 10 * rng.random(n), rng.random(n), 0.01 * rng.standard_normal(n)
        c4 = np.full(n, core4)
        us, ws = symmetric_self_induced_velocity(x, z, g, core4)
        ua, wa = induced_velocity(x, z, x, z, g, c4)
        err = max(np.abs(us - ua).max() / np.abs(ua).max(), np.abs(ws - wa).max() / np.abs(wa).max())
        t_sym, t_all = [], []
        for _ in range(15):  # interleaved: both see the same machine load
            t0 = time.perf_counter()
            symmetric_self_induced_velocity(x, z, g, core4)
            t_sym.append(time.perf_counter() - t0)
            t0 = time.perf_counter()
            induced_velocity(x, z, x, z, g, c4)
            t_all.append(time.perf_counter() - t0)
        print(f"| {n} | {1e3 * min(t_sym):.3f} ms | {1e3 * min(t_all):.3f} ms | {min(t_all) / min(t_sym):.2f} | {err:.1e} |")


if __name__ == "__main__":
    main()
