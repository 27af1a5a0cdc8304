"""Fast summation of the wake's self-induction for large wakes: FMM far field, exact near field.

The point-vortex part of the sum comes from the 2-D Laplace fast multipole method of ``pyfmmlib``
(FMMLIB2D; its ``iprec`` sets the relative accuracy: 1 → 0.5e-6, 2 → 0.5e-9). The Vatistas core
changes the kernel only near each vortex: for every pair closer than ``cutoff`` (a multiple of the
core radius) the difference between the cored and the point kernel,

    Γ (z − z_s, −(x − x_s)) / 2π · [1/√(r_c⁴ + r⁴) − 1/r²],

is added exactly (neighbours found with a compiled cell list). Beyond the cutoff that difference is
below r_c⁴/(2r⁴) of the point kernel (3·10⁻⁶ at 20 r_c), so the result agrees with direct summation
to about 1e-7 relative (measured in the tests and the benchmarks).

Use: ``SolverConfig(fast_summation=N)`` switches the wake–wake pass to this above N free vortices.
"""

from __future__ import annotations

import math

import numpy as np
from .jit import njit

__all__ = ["fmm_self_induced_velocity"]

INV_2PI = 1.0 / (2.0 * math.pi)


@njit(cache=True)
def _near_correction(x, z, g, core4, cutoff, out_u, out_w):
    """Add the exact core correction of every pair closer than ``cutoff`` to (``out_u``, ``out_w``).

    Parameters
    ----------
    x, z : ndarray of float64
        Vortex positions [length], inertial x downstream, z up.
    g : ndarray of float64
        Circulations Γ [length²/time], clockwise positive.
    core4 : float
        Core radius to the fourth power, r_c⁴ [length⁴].
    cutoff : float
        Pair distance [length] below which the correction is added; also the cell size of the cell
        list (neighbours are searched in the 3 × 3 cells around each vortex).
    out_u, out_w : ndarray of float64
        The point-vortex velocity [length/time], incremented in place by
        Γ (z − z_s, −(x − x_s)) / 2π · [1/√(r_c⁴ + r⁴) − 1/r²] of each near pair.
    """
    n = x.shape[0]
    xmin, zmin = x.min(), z.min()
    nx = int((x.max() - xmin) / cutoff) + 1
    nz = int((z.max() - zmin) / cutoff) + 1
    cell = np.empty(n, dtype=np.int64)
    for i in range(n):
        cell[i] = int((x[i] - xmin) / cutoff) * nz + int((z[i] - zmin) / cutoff)
    order = np.argsort(cell, kind="mergesort")
    start = np.full(nx * nz + 1, -1, dtype=np.int64)
    counts = np.zeros(nx * nz, dtype=np.int64)
    for i in range(n):
        counts[cell[i]] += 1
    start[0] = 0
    for c in range(nx * nz):
        start[c + 1] = start[c] + counts[c]
    cut2 = cutoff * cutoff
    for i in range(n):
        ci = int((x[i] - xmin) / cutoff)
        cj = int((z[i] - zmin) / cutoff)
        u = 0.0
        w = 0.0
        for a in range(max(ci - 1, 0), min(ci + 2, nx)):
            for b in range(max(cj - 1, 0), min(cj + 2, nz)):
                c = a * nz + b
                for k in range(start[c], start[c + 1]):
                    j = order[k]
                    if j == i:
                        continue
                    dx = x[i] - x[j]
                    dz = z[i] - z[j]
                    r2 = dx * dx + dz * dz
                    if r2 >= cut2 or r2 == 0.0:
                        continue
                    f = g[j] * (1.0 / math.sqrt(core4 + r2 * r2) - 1.0 / r2)
                    u += f * dz
                    w -= f * dx
        out_u[i] += u * INV_2PI
        out_w[i] += w * INV_2PI


def fmm_self_induced_velocity(x, z, g, core_radius: float, precision: int = 2, cutoff_cores: float = 20.0):
    """Velocity the vortices (x, z, Γ = g) induce on each other with a Vatistas core.

    FMM far field plus the exact near-field core correction (see the module docstring).

    Parameters
    ----------
    x, z : ndarray of float64
        Vortex positions [length], inertial x downstream, z up.
    g : ndarray of float64
        Circulations Γ [length²/time], clockwise positive.
    core_radius : float
        The Vatistas core radius r_c [length]; 0 gives point vortices (no near-field correction).
    precision : int, optional
        pyfmmlib's ``iprec`` (1 → 0.5e-6, 2 → 0.5e-9 relative accuracy), default 2.
    cutoff_cores : float, optional
        The near-field correction is added within this many core radii, default 20.

    Returns
    -------
    u, w : ndarray of float64
        The velocity at each vortex [length/time].

    Raises
    ------
    RuntimeError
        If pyfmmlib's ``lfmm2dparttarg`` reports an error (``ier`` ≠ 0).
    """
    import pyfmmlib

    n = x.shape[0]
    src = np.ascontiguousarray(np.vstack([x, z]))
    q = (g * INV_2PI).astype(np.complex128)
    dummy_t = np.zeros((2, 1))
    out = pyfmmlib.lfmm2dparttarg(precision, src, 1, q, 0, np.zeros(n, np.complex128), np.zeros((2, n)),
                                  0, 1, 0, 0, dummy_t, 0, np.zeros(1, np.complex128), 0,
                                  np.zeros((2, 1), np.complex128), 0, np.zeros((3, 1), np.complex128))
    ier, fld = out[0], out[2]
    if ier != 0:
        raise RuntimeError(f"pyfmmlib lfmm2dparttarg failed (ier = {ier})")
    u = np.ascontiguousarray(fld[1].real)
    w = np.ascontiguousarray(-fld[0].real)
    if core_radius > 0:
        _near_correction(x, z, g, core_radius**4, cutoff_cores * core_radius, u, w)
    return u, w
