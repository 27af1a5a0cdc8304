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

__all__ = ["induced_velocity", "PARALLEL_THRESHOLD"]

INV_2PI = 1.0 / (2.0 * math.pi)
_TINY = 1e-300  # keeps 0/0 at r = r_c = 0 finite; leaves every other distance unchanged
PARALLEL_THRESHOLD = 40_000  # target × source pairs above which both cores are used

_FASTMATH = {"reassoc", "contract", "arcp"}  # vectorisable; keeps NaN/Inf semantics


def _body(tx, tz, sx, sz, sg, sc4, out_u, out_w, i):
    xi = tx[i]
    zi = tz[i]
    u = 0.0
    w = 0.0
    for j in range(sx.shape[0]):
        dx = xi - sx[j]
        dz = zi - sz[j]
        r2 = dx * dx + dz * dz
        f = sg[j] / (math.sqrt(r2 * r2 + sc4[j]) + _TINY)
        u += f * dz
        w -= f * dx
    out_u[i] = u * INV_2PI
    out_w[i] = w * INV_2PI


_body_jit = nb.njit(inline="always", fastmath=_FASTMATH, cache=True)(_body)


@nb.njit(fastmath=_FASTMATH, cache=True)
def _induce_serial(tx, tz, sx, sz, sg, sc4, out_u, out_w):
    for i in range(tx.shape[0]):
        _body_jit(tx, tz, sx, sz, sg, sc4, out_u, out_w, i)


@nb.njit(parallel=True, fastmath=_FASTMATH, cache=True)
def _induce_parallel(tx, tz, sx, sz, sg, sc4, out_u, out_w):
    for i in nb.prange(tx.shape[0]):
        _body_jit(tx, tz, sx, sz, sg, sc4, out_u, out_w, i)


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


def induced_velocity_numpy(tx, tz, sx, sz, sg, sc4):
    """The same sum in plain numpy (reference for tests and benchmarks; O(targets × sources) memory)."""
    dx = tx[:, None] - sx[None, :]
    dz = tz[:, None] - sz[None, :]
    r2 = dx * dx + dz * dz
    f = sg[None, :] / (np.sqrt(r2 * r2 + sc4[None, :]) + _TINY)
    return (f * dz).sum(axis=1) * INV_2PI, -(f * dx).sum(axis=1) * INV_2PI
