"""Compiled induction kernels: the velocity that a set of vortices induces at a set of points.

A vortex of circulation Γ (clockwise positive, the project's convention) at (xs, zs) induces at
(x, z), with r² = (x − xs)² + (z − zs)² and the Vatistas n = 2 core of radius r_c,

    u =  Γ (z − zs) / (2π √(r_c⁴ + r⁴)),      w = −Γ (x − xs) / (2π √(r_c⁴ + r⁴)).

r_c = 0 gives the point vortex. Each source carries its own r_c⁴, so one pass serves sources of
different kinds (TEV, LEV, bound panel vortices). A source on top of a target (self-induction)
contributes exactly zero.

The sum for each target runs over the sources in their given order in one thread, so the result
does not depend on the number of threads (bitwise). Small problems use the serial kernel; the
choice depends on the problem size only, never on the thread count.
"""

from __future__ import annotations

import math

import numba as nb
import numpy as np

__all__ = ["induced_velocity", "self_induced_velocity", "PARALLEL_THRESHOLD"]

INV_2PI = 1.0 / (2.0 * math.pi)
_TINY = 1e-300  # keeps 0/0 at r = r_c = 0 finite; leaves every other distance unchanged
PARALLEL_THRESHOLD = 40_000  # target × source pairs above which both cores are used

# No "reassoc": a vectorised reduction's grouping can depend on the arrays' alignment in memory, and
# then two runs of the same case differ in the last bits (seen beyond ~400 vortices). Sums run in
# index order; results depend on the inputs only.
_FASTMATH = {"contract", "arcp"}


@nb.njit(fastmath=_FASTMATH, error_model="numpy", cache=True)
def _target_sum(xi, zi, sx, sz, sg, sc4):
    """Σ over the sources for one target (a function of its own, so that LLVM vectorises it)."""
    u = 0.0
    w = 0.0
    for j in range(sx.shape[0]):
        dx = xi - sx[j]
        dz = zi - sz[j]
        r2 = dx * dx + dz * dz
        f = sg[j] / (math.sqrt(r2 * r2 + sc4[j]) + _TINY)
        u += f * dz
        w -= f * dx
    return u * INV_2PI, w * INV_2PI


@nb.njit(cache=True)
def _induce_serial(tx, tz, sx, sz, sg, sc4, out_u, out_w):
    for i in range(tx.shape[0]):
        out_u[i], out_w[i] = _target_sum(tx[i], tz[i], sx, sz, sg, sc4)


@nb.njit(parallel=True, cache=True)
def _induce_parallel(tx, tz, sx, sz, sg, sc4, out_u, out_w):
    for i in nb.prange(tx.shape[0]):
        out_u[i], out_w[i] = _target_sum(tx[i], tz[i], sx, sz, sg, sc4)


def induced_velocity(tx, tz, sx, sz, sg, sc4):
    """Velocity (u, w) induced at targets (tx, tz) by sources (sx, sz, Γ = sg, r_c⁴ = sc4).

    All inputs are 1-D float64 arrays (sources of equal length). Returns two new float64 arrays
    of the targets' length, in the inertial x (downstream) and z (up) directions.
    """
    n_t = tx.shape[0]
    out_u = np.empty(n_t)
    out_w = np.empty(n_t)
    if n_t == 0:
        return out_u, out_w
    if sx.shape[0] == 0:
        out_u[:] = 0.0
        out_w[:] = 0.0
        return out_u, out_w
    if n_t * sx.shape[0] >= PARALLEL_THRESHOLD:
        _induce_parallel(tx, tz, sx, sz, sg, sc4, out_u, out_w)
    else:
        _induce_serial(tx, tz, sx, sz, sg, sc4, out_u, out_w)
    return out_u, out_w


# Self-induction of one set of vortices with one core radius: each pair once (Newton's third law),
# half the work of the general kernel. The rows are dealt to a fixed number of chunks, each with its
# own accumulators, and the chunks are summed in a fixed order: the result depends on N_CHUNKS (a
# constant), never on the number of threads.
N_CHUNKS = 16


@nb.njit(fastmath=_FASTMATH, error_model="numpy", cache=True)
def _row(i, x, z, g, c4, qz, qx):
    """Row i of the pair sum (j > i): its own velocity, and the kernel values kept in qz, qx."""
    xi = x[i]
    zi = z[i]
    u = 0.0
    w = 0.0
    for j in range(i + 1, x.shape[0]):
        dx = xi - x[j]
        dz = zi - z[j]
        r2 = dx * dx + dz * dz
        q = 1.0 / (math.sqrt(r2 * r2 + c4) + _TINY)
        a = q * dz
        b = q * dx
        qz[j] = a
        qx[j] = b
        u += g[j] * a
        w -= g[j] * b
    return u, w


@nb.njit(fastmath=_FASTMATH, error_model="numpy", cache=True)
def _react(i, gi, qz, qx, au, aw):
    """The reaction of row i on the vortices j > i (Newton's third law)."""
    for j in range(i + 1, au.shape[0]):
        au[j] -= gi * qz[j]
        aw[j] += gi * qx[j]


@nb.njit(parallel=True, cache=True)
def _self_induce(x, z, g, c4, out_u, out_w):
    n = x.shape[0]
    acc_u = np.zeros((N_CHUNKS, n))
    acc_w = np.zeros((N_CHUNKS, n))
    scratch_z = np.empty((N_CHUNKS, n))  # one scratch row per chunk, allocated here so that no
    scratch_x = np.empty((N_CHUNKS, n))  # allocation inside the parallel loop can be shared
    for ch in nb.prange(N_CHUNKS):
        au = acc_u[ch]
        aw = acc_w[ch]
        qz = scratch_z[ch]
        qx = scratch_x[ch]
        for i in range(ch, n, N_CHUNKS):
            u, w = _row(i, x, z, g, c4, qz, qx)
            _react(i, g[i], qz, qx, au, aw)
            au[i] += u
            aw[i] += w
    for i in nb.prange(n):
        su = 0.0
        sw = 0.0
        for ch in range(N_CHUNKS):
            su += acc_u[ch, i]
            sw += acc_w[ch, i]
        out_u[i] = su * INV_2PI
        out_w[i] = sw * INV_2PI


def self_induced_velocity(x, z, g, core4: float):
    """Velocity (u, w) that vortices (x, z, Γ = g) with one Vatistas core r_c⁴ = ``core4`` induce on
    each other (each pair computed once). For small sets the general kernel is used."""
    n = x.shape[0]
    if n * n < 4 * PARALLEL_THRESHOLD:
        return induced_velocity(x, z, x, z, g, np.full(n, core4))
    out_u = np.empty(n)
    out_w = np.empty(n)
    _self_induce(x, z, g, float(core4), out_u, out_w)
    return out_u, out_w


def induced_velocity_numpy(tx, tz, sx, sz, sg, sc4):
    """The same sum in plain numpy (reference for tests and benchmarks; O(targets × sources) memory)."""
    dx = tx[:, None] - sx[None, :]
    dz = tz[:, None] - sz[None, :]
    r2 = dx * dx + dz * dz
    f = sg[None, :] / (np.sqrt(r2 * r2 + sc4[None, :]) + _TINY)
    return (f * dz).sum(axis=1) * INV_2PI, -(f * dx).sum(axis=1) * INV_2PI
