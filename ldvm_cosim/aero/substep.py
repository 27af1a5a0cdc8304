"""One LDVM sub-step, compiled: the arithmetic of :meth:`AeroSolver._advance` (docs/formulation.md).

The solver keeps what is Python's business (validating the input, the camber deformation, which is
pluggable, the state objects, the loads record) and hands the numbers to compiled functions:

1. :func:`_solve` — the geometry at t + dt, the free vortices' downwash on the plate, the new TEV and
   Kelvin's theorem (1×1), the LEV and Kelvin with A_0 = ±LESP_crit (2×2) when |A_0| exceeds
   LESP_crit, the rates and the load coefficients, and (serial direct pass) the convection
   velocities of every free vortex;
2. :func:`_convect` — Adams–Bashforth or Euler convection, the vortices kept off the plate, and
   the far-wake management with the shift of the Fourier history it makes on the plate.

The entry points: :func:`advance` runs both in one call (small and medium wakes); for large wakes
:func:`solve` and :func:`convect` are called separately, and in between Python computes the
velocities with fast summation (an FMM) or the parallel direct pass.

Notes
-----
**Same numbers as numpy.** Every expression is evaluated in the order the numpy formulation of the
step evaluated it (the numpy version of the sub-step that this module replaced), with
no fast-math flags, so the results are the same to the bit: sums use numpy's pairwise summation
(:func:`~ldvm_cosim.aero.summation.pairwise_sum`), matrix–vector products call BLAS as numpy does, and
the fourth power of the plate cores is taken by numpy itself (its vectorised ``pow`` rounds
differently from the C library's, so it is called back through ctypes: :data:`POW4`, the ``pow4``
argument). ``tests/test_substep.py`` holds the step to that formulation's results.

One deliberate difference, in the far-wake merging only: the Fourier shift a merge makes is the part
of the merged vortices minus that of the vortices they replace (:func:`_merge_shift`), no longer the
whole managed wake's part minus the whole moved wake's (two passes over the wake). The two are the
same sum; they differ by round-off (1e-14 in A_n), and runs that merge differ from the numpy
formulation's at that level. Removal alone never needed a shift (it is exactly zero).

Units and signs are the solver's: lengths in chords times ``chord``, time in the config's unit,
circulation clockwise positive, x downstream, z up, α nose up.
"""

from __future__ import annotations

import ctypes
import math
import os
from collections import namedtuple

import numpy as np

from .fastsum import fmm_self_induced_velocity
from .kernels import induce, induced_velocity, runs_parallel
from .lesp import kelvin_tev, kelvin_tev_lev
from .loads import closed_form_coefficients, coefficients_of, generalised_forces, pressure_elements
from .penetration import mirror_crossed, near_wall_points, take_off_wall_flux
from .summation import pairwise_sum
from .wake_management import fade, manage
from .jit import njit

__all__ = ["Params", "POW4", "step", "advance", "solve", "convect", "convection_sources", "gust_slopes", "gust_velocity", "cache_is_warm", "OK",
           "NOT_FINITE", "SINGULAR", "WakeArrays", "Kinematics", "Shedding", "Solved", "Convected", "SubStep"]

# status codes of solve()
OK, NOT_FINITE, SINGULAR = 0, 1, 2

#: Everything constant in a run that the sub-step needs (built once by the solver).
Params = namedtuple("Params", [
    "chord", "u_ref", "core4", "pivot",
    "tev_fraction", "tev_first_offset", "lev_divisor", "keep_sides",
    "plate_core_ratio", "plate_core_tev_c", "plate_core_tev_max_c", "c4_tev_const", "c4_lev", "far_d2", "c4_far",
    "lesp_on", "lesp_crit", "rate_order", "lev_pressure_correction", "closed_form", "cm_a1_coeff",
    "ab2", "ab2_lev", "remove_on", "fade_outer", "fade_width", "merge_on", "merge_start", "merge_tol",
    "lev_merge_on", "lev_merge_tol", "core_growth", "frozen", "frozen_lev", "wall_reach",
    "swept_tev_core",
])

_TEV, _LEV = 0, 1

#: The free vortices as arrays (see :class:`~ldvm_cosim.aero.wake.Wake`).
WakeArrays = namedtuple("WakeArrays", ["x", "z", "gamma", "kind", "birth", "vx", "vz"])

#: The aerofoil at the end of the sub-step (:func:`_kinematics`): η and inertial X, Z at the nodes;
#: η, ∂η/∂x and the motion's normal velocity W_kin at the quadrature points (with the gust's part);
#: U cos α + ḣ sin α; the gust's vertical velocity w_g at the quadrature points (empty without a gust).
Kinematics = namedtuple("Kinematics", ["eta_nodes", "x_nodes", "z_nodes", "eta_q", "eta_x_q", "w_kin",
                                       "tangential", "gust_q"])

#: The Kelvin/LESP solution (:func:`_kelvin_lesp`): status (``OK``, or why the step is refused),
#: the 2×2 determinant (NaN without an LEV), A_0…A_M, Γ of the new TEV and LEV, whether an LEV was
#: shed, their positions, the body-axis chordwise velocity at the nodes of the existing wake and
#: of a unit TEV and LEV, and the circulation each existing vortex induces with.
Shedding = namedtuple("Shedding", ["status", "det", "a", "gamma_tev", "gamma_lev", "shed", "tev_x", "tev_z",
                                   "lev_x", "lev_z", "u_nodes", "u_tev", "u_lev", "gamma_inducing"])

#: What :func:`solve` returns: the shedding's status, det, the wake with the new vortices, A_n,
#: Γ_TEV, Γ_LEV, shed, Γ_LE after the step, the load coefficients (cn, cs, cx_pressure, cl, cd, cm,
#: ch), the camber line's X, Z and η at the nodes, ∂η/∂x at the quadrature points, the panel
#: vortices (x, z, Γ), the circulation each free vortex induces with, and the convection velocities
#: (empty unless computed here), the modal generalised forces C_Qj (empty without modes or loads), and
#: the near-wall vortices with the wall beneath them (:func:`_wall_points`; empty arrays unless
#: ``Scheme.near_wall`` is "no_flux").
Solved = namedtuple("Solved", ["status", "det", "wake", "a", "gamma_tev", "gamma_lev", "shed", "gamma_le", "coef",
                               "x_nodes", "z_nodes", "eta_nodes", "eta_x_q", "panel_x", "panel_z", "panel_gamma",
                               "gamma_inducing", "vx", "vz", "q_force", "wall"])

#: What :func:`convect` returns: the moved wake, the Fourier history for the rates (A_n now and one
#: step earlier, shifted by a merge), and the circulation removed from the far wake.
Convected = namedtuple("Convected", ["wake", "a_hist0", "a_hist1", "removed"])

#: One whole sub-step (:func:`advance`, :func:`step`): as :data:`Solved` and :data:`Convected`, and
#: the numbers of TEVs and LEVs after shedding, before the far-wake management, and C_Qj.
SubStep = namedtuple("SubStep", ["status", "det", "wake", "a", "a_hist0", "a_hist1", "removed", "gamma_tev",
                                 "gamma_lev", "shed", "gamma_le", "coef", "eta_nodes", "n_tev", "n_lev", "q_force"])


# ---------------------------------------------------------------------------------------- helpers
def _numpy_fourth_power(src: int, dst: int, n: int) -> None:
    """dst[:n] = src[:n] ** 4 with numpy's pow (called back from compiled code through ctypes;
    numba's object mode would do the same but cannot be cached)."""
    a = np.frombuffer((ctypes.c_double * n).from_address(src))
    b = np.frombuffer((ctypes.c_double * n).from_address(dst))
    np.power(a, 4.0, out=b)


#: The callback the compiled functions take as their ``pow4`` argument.
POW4 = ctypes.CFUNCTYPE(None, ctypes.c_int64, ctypes.c_int64, ctypes.c_int64)(_numpy_fourth_power)


@njit(cache=True)
def _fourth_power(r, pow4):
    """r⁴ elementwise exactly as numpy computes ``r ** 4`` (its vectorised pow rounds differently
    from the C library's, which numba would call)."""
    out = np.empty_like(r)
    if r.shape[0] > 0:
        pow4(r.ctypes.data, out.ctypes.data, r.shape[0])
    return out


@njit(cache=True)
def _plate_core4(p, x, z, kind, x_te, z_te, pow4, x_le, z_le):
    """r_c⁴ of each free vortex for its velocity on the plate (``Scheme.plate_core_*``): for a TEV
    at distance d from the TE, r_c = max(r_min, min(r_max, ratio · d)); with
    ``Scheme.plate_core_swept_tev``, for a TEV a distance s upstream of the TE's line (normal to the
    chord through the TE, the LE at (x_le, z_le)), at least r_max · min(1, s / r_max).

    Beyond d² = ``far_d2`` (a hair more than (r_max / ratio)²) ratio · d exceeds r_max whatever
    the rounding, and r_c⁴ is the constant ``c4_far`` (computed by numpy): only the vortices near
    the TE need the distance (np.hypot) and numpy's pow, which are most of the cost."""
    n = x.shape[0]
    if p.plate_core_ratio > 0.0:
        near = np.empty(n, dtype=np.int64)
        n_near = 0
        for i in range(n):
            dx = x[i] - x_te
            dz = z[i] - z_te
            if kind[i] != _LEV and not (dx * dx + dz * dz > p.far_d2):
                near[n_near] = i
                n_near += 1
        c4 = np.full(n, p.c4_far)
        if n_near > 0:
            rc = np.empty(n_near)
            for k in range(n_near):
                i = near[k]
                d = np.hypot(x[i] - x_te, z[i] - z_te)
                rc[k] = max(p.plate_core_tev_c, min(p.plate_core_tev_max_c, p.plate_core_ratio * d))
            c4_near = _fourth_power(rc, pow4)
            for k in range(n_near):
                c4[near[k]] = c4_near[k]
    else:
        c4 = np.full(n, p.c4_tev_const)
    if p.swept_tev_core:
        cx, cz = x_te - x_le, z_te - z_le
        length = math.hypot(cx, cz)
        r_max = p.plate_core_tev_max_c
        for i in range(n):
            if kind[i] != _LEV:
                s = -((x[i] - x_te) * cx + (z[i] - z_te) * cz) / length  # upstream of the TE's line
                if s > 0.0:
                    r = s if s < r_max else r_max  # r_max min(1, s / r_max), defined at r_max = 0
                    c4[i] = max(c4[i], (r * r) * (r * r))
    for i in range(n):
        if kind[i] == _LEV:
            c4[i] = p.c4_lev
    return c4


@njit(cache=True)
def _inducing(p, x, gamma, x_te):
    """The circulation each free vortex induces with (faded beyond ``remove_beyond``)."""
    if not p.remove_on or x.shape[0] == 0:
        return gamma.copy()
    return fade(gamma, x, x_te, p.fade_outer, p.fade_width)


@njit(cache=True)
def _camber_points(x_rel, eta_af, eta_d, c, ca, sa, x_piv, h):
    """The deformed camber line η = η_af + c·η_def at body stations x − x_p = ``x_rel``, and its
    inertial (X, Z) = (x_p + x_rel cos α + η sin α, h − x_rel sin α + η cos α)."""
    n = x_rel.shape[0]
    eta = np.empty(n)
    x = np.empty(n)
    z = np.empty(n)
    for i in range(n):
        eta[i] = eta_af[i] + c * eta_d[i]
        x[i] = x_piv + x_rel[i] * ca + eta[i] * sa
        z[i] = h - x_rel[i] * sa + eta[i] * ca
    return eta, x, z


@njit(cache=True)
def _to_body(ux, uz, ca, sa):
    """Body-axis components (u along the chord, w along the normal) of inertial velocities (ux, uz)."""
    n = ux.shape[0]
    u = np.empty(n)
    w = np.empty(n)
    for i in range(n):
        u[i] = ux[i] * ca - uz[i] * sa
        w[i] = ux[i] * sa + uz[i] * ca
    return u, w


@njit(cache=True)
def _fourier_of(grid, u_b, w_b, etax_q, u_ref, w_q=None):
    """A_0…A_M of a velocity (u_b, w_b) in body axes at the nodes, plus a normal velocity ``w_q`` at
    the quadrature points if given: (project @ (w_q + η_x · (interp @ u)) − project_nodes @ w) / U."""
    project, project_nodes, interp = grid[0], grid[1], grid[2]
    u_q = interp @ u_b
    v = np.empty(u_q.shape[0])
    for i in range(u_q.shape[0]):
        if w_q is None:
            v[i] = etax_q[i] * u_q[i]
        else:
            v[i] = w_q[i] + etax_q[i] * u_q[i]
    p1 = project @ v
    p2 = project_nodes @ w_b
    out = np.empty(p1.shape[0])
    for j in range(p1.shape[0]):
        out[j] = (p1[j] - p2[j]) / u_ref
    return out


@njit(cache=True)
def _wake_at_nodes(p, x, z, gamma, c4, xn, zn, ca, sa):
    """The free vortices' velocity at the plate nodes (xn, zn), body axes (u along the chord, w
    normal), and the circulation each vortex induces with (faded far downstream); ``c4``: their
    plate cores (:func:`_plate_core4`)."""
    g_ind = _inducing(p, x, gamma, xn[xn.shape[0] - 1])
    ux, uz = induce(xn, zn, x, z, g_ind, c4)
    u_n, w_n = _to_body(ux, uz, ca, sa)
    return u_n, w_n, g_ind


@njit(cache=True)
def _merge_shift(p, grid, was, now, xn, zn, ca, sa, etax_q, pow4):
    """What a merge changes in A_0…A_M for the plate at nodes (xn, zn): the part of the vortices
    ``now`` minus that of the vortices ``was`` (:func:`~ldvm_cosim.aero.wake_management.manage`); every
    other vortex is the same before and after, and its part cancels."""
    wx, wz, wg, wk = was
    nx_, nz_, ng, nk = now
    a, n = nx_.shape[0], nx_.shape[0] + wx.shape[0]
    x, z, g = np.empty(n), np.empty(n), np.empty(n)
    kind = np.empty(n, dtype=np.int8)
    x[:a], z[:a], g[:a], kind[:a] = nx_, nz_, ng, nk
    x[a:], z[a:], kind[a:] = wx, wz, wk
    for i in range(wx.shape[0]):
        g[a + i] = -wg[i]
    c4 = _plate_core4(p, x, z, kind, xn[xn.shape[0] - 1], zn[zn.shape[0] - 1], pow4, xn[0], zn[0])
    u_n, w_n, _ = _wake_at_nodes(p, x, z, g, c4, xn, zn, ca, sa)
    return _fourier_of(grid, u_n, w_n, etax_q, p.u_ref)


@njit(cache=True)
def _unit_influence(p, grid, px, pz, c4, xn, zn, ca, sa, etax_q):
    """Body-axis velocity at the nodes of a unit vortex at (px, pz) with plate core ``c4`` = r_c⁴,
    and its A_0…A_M."""
    vx, vz = induce(xn, zn, np.array([px]), np.array([pz]), np.ones(1), np.array([c4]))
    ub, wb = _to_body(vx, vz, ca, sa)
    return ub, _fourier_of(grid, ub, wb, etax_q, p.u_ref)


@njit(cache=True)
def free_core4(p, birth, t):
    """r_c⁴ of each free vortex as a source of the free vortices' convection [length⁴].

    The wake core r_0 (``SolverConfig.core_radius``), spread by the age t − t_birth when
    ``Scheme.core_spreading`` is on: r_c² = r_0² + ``core_growth`` · (t − t_birth), with
    ``core_growth`` = 4 ν_eff [length²/time] (Lamb–Oseen's growth of a diffusing core)."""
    n = birth.shape[0]
    c4 = np.full(n, p.core4)
    if p.core_growth > 0.0:
        r2 = math.sqrt(p.core4)
        for i in range(n):
            age = t - birth[i]
            if age > 0.0:
                q = r2 + p.core_growth * age
                c4[i] = q * q
    return c4


@njit(cache=True)
def convection_sources(x, z, g_ind, xp, zp, gp, core4, panel_c4):
    """The sources that convect the free vortices, in one set of arrays.

    Parameters
    ----------
    x, z : ndarray
        Inertial positions of the free vortices [length].
    g_ind : ndarray
        The circulation each free vortex induces with [length²/time], clockwise positive.
    xp, zp, gp : ndarray
        The bound sheet lumped at the panel midpoints: positions [length] and circulations.
    core4 : ndarray
        r_c⁴ of the free vortices [length⁴] (:func:`free_core4`).
    panel_c4 : ndarray
        r_c⁴ of the panel vortices [length⁴].

    Returns
    -------
    x, z, gamma, core4 : ndarray
        The free vortices, then the panel vortices (x, z, Γ, r_c⁴).
    """
    n, n_p = x.shape[0], xp.shape[0]
    sx = np.empty(n + n_p)
    sz = np.empty(n + n_p)
    sg = np.empty(n + n_p)
    sc = np.empty(n + n_p)
    sx[:n] = x
    sx[n:] = xp
    sz[:n] = z
    sz[n:] = zp
    sg[:n] = g_ind
    sg[n:] = gp
    sc[:n] = core4
    sc[n:] = panel_c4
    return sx, sz, sg, sc


@njit(cache=True)
def _rate(f1, f0, fm1, h2, h1, n_hist, order):
    """df/dt (elementwise) at the newest point from values at t, t − h2, t − h2 − h1."""
    out = np.empty(f1.shape[0])
    for i in range(f1.shape[0]):
        out[i] = _rate_scalar(f1[i], f0[i], fm1[i], h2, h1, n_hist, order)
    return out


@njit(cache=True)
def _rate_scalar(f1, f0, fm1, h2, h1, n_hist, order):
    """df/dt at the newest point from values at t, t − h2, t − h2 − h1 (BDF1/BDF2, variable step)."""
    if n_hist == 0:
        return 0.0
    if n_hist == 1 or order == 1:
        return (f1 - f0) / h2
    c1 = (2.0 * h2 + h1) / (h2 * (h2 + h1))
    c0 = -(h2 + h1) / (h2 * h1)
    cm1 = h2 / (h1 * (h2 + h1))
    return c1 * f1 + c0 * f0 + cm1 * fm1


@njit(cache=True)
def _last_of(kind, k):
    """The index of the last vortex of kind ``k`` in ``kind`` (−1 if there is none)."""
    for i in range(kind.shape[0] - 1, -1, -1):
        if kind[i] == k:
            return i
    return -1


@njit(cache=True)
def gust_slopes(gx, gw):
    """The slopes dw_g/dX of the gust field's shape-preserving cubic Hermite interpolant.

    Fritsch–Carlson slopes (the PCHIP rule): at an interior point the weighted harmonic mean of the
    two neighbouring secants when they have the same sign, else 0; at the two ends the one-sided
    three-point slope, limited so that the interpolant stays monotone on the end interval (no slope
    of the secant's opposite sign, at most three times the secant when the data turn there). With
    these slopes the cubic between two points stays between their values: a sharp-edged gust, a
    ramp one step wide in the history, is not made to overshoot, and a constant stretch stays
    constant to the bit.

    Parameters
    ----------
    gx : ndarray
        The points' inertial X [length], strictly increasing.
    gw : ndarray
        The gust there [velocity].

    Returns
    -------
    ndarray
        dw_g/dX at the points [velocity/length]; zeros for fewer than two points.
    """
    n = gx.shape[0]
    m = np.zeros(n)
    if n < 2:
        return m
    h = np.empty(n - 1)
    d = np.empty(n - 1)
    for k in range(n - 1):
        h[k] = gx[k + 1] - gx[k]
        d[k] = (gw[k + 1] - gw[k]) / h[k]
    if n == 2:
        m[0] = d[0]
        m[1] = d[0]
        return m
    for k in range(1, n - 1):
        if d[k - 1] * d[k] > 0.0:
            w1 = 2.0 * h[k] + h[k - 1]
            w2 = h[k] + 2.0 * h[k - 1]
            m[k] = (w1 + w2) / (w1 / d[k - 1] + w2 / d[k])
    m[0] = _end_slope(h[0], h[1], d[0], d[1])
    m[n - 1] = _end_slope(h[n - 2], h[n - 3], d[n - 2], d[n - 3])
    return m


@njit(cache=True)
def _end_slope(h0, h1, d0, d1):
    """The end slope of :func:`gust_slopes`: three-point, shape-preserving (h0, d0: the end interval)."""
    s = ((2.0 * h0 + h1) * d0 - h0 * d1) / (h0 + h1)
    if s * d0 <= 0.0:
        return 0.0
    if d0 * d1 < 0.0 and abs(s) > 3.0 * abs(d0):
        return 3.0 * d0
    return s


@njit(cache=True)
def _gust_at(x, gust):
    """The frozen gust's vertical velocity w_g at inertial abscissae ``x``.

    ``gust`` = (gx, gw, gm, w_up): the field's points in increasing X (the leading edge's positions
    when each input arrived), their values and slopes (:func:`gust_slopes`), and the newest input.
    Between two points w_g is the cubic Hermite interpolant of the values and slopes (as the body
    state is between the two ends of a step); downstream of the last point it is that point's value;
    upstream of the first point (fluid the leading edge has not reached) it is ``w_up``. Empty
    ``gx``: no gust (not called).
    """
    gx, gw, gm, w_up = gust
    n = x.shape[0]
    n_g = gx.shape[0]
    out = np.empty(n)
    for i in range(n):
        xi = x[i]
        if xi < gx[0]:
            out[i] = w_up
        elif xi >= gx[n_g - 1]:
            out[i] = gw[n_g - 1]
        else:
            k = np.searchsorted(gx, xi, side="right") - 1
            hk = gx[k + 1] - gx[k]
            t = (xi - gx[k]) / hk
            t2 = t * t
            t3 = t2 * t
            out[i] = ((2.0 * t3 - 3.0 * t2 + 1.0) * gw[k] + (t3 - 2.0 * t2 + t) * hk * gm[k]
                      + (3.0 * t2 - 2.0 * t3) * gw[k + 1] + (t3 - t2) * hk * gm[k + 1])
    return out


def gust_velocity(x, gust):
    """:func:`_gust_at` called from Python (the same compiled rule; ``gust`` as there)."""
    return _gust_at(np.ascontiguousarray(x, dtype=np.float64), gust)


# ---------------------------------------------------------------------------------------- phases
@njit(cache=True)
def _kinematics(p, geom, deform, body, gust):
    """The aerofoil at t1: the deformed camber line at the nodes (η and inertial X, Z) and at the
    quadrature points (η, ∂η/∂x), and the motion's normal velocity there,
    W_kin = −U sin α + ḣ cos α − α̇ (x − x_p) + ∂η/∂t + ∂η/∂x (U cos α + ḣ sin α − α̇ η);
    with a gust w_g (``gust``, see :func:`_gust_at`, taken at each point's inertial X) also
    − w_g cos α and, in the slope term, − w_g sin α: a local plunge ḣ = −w_g."""
    c = p.chord
    alpha, ca, sa, ad, h, hd, uf1, x_piv = body
    eta_d_n, rate_d_n, eta_d_q, slope_d_q, rate_d_q, eta_d_p = deform
    x_rel_nodes, x_rel_q, x_rel_panel, eta_af_nodes, eta_af_q, eta_af_panel, slope_af_q, force_w_q, panel_c4 = geom
    # (explicit loops rather than array expressions: the same arithmetic, and numba compiles loops
    # several times faster)
    eta_n, xn, zn = _camber_points(x_rel_nodes, eta_af_nodes, eta_d_n, c, ca, sa, x_piv, h)
    n_q = x_rel_q.shape[0]
    eta_q = np.empty(n_q)
    etax_q = np.empty(n_q)
    w_kin = np.empty(n_q)
    s_kin = -uf1 * sa + hd * ca
    s_tan = uf1 * ca + hd * sa
    for i in range(n_q):
        eta_q[i] = eta_af_q[i] + c * eta_d_q[i]
        etax_q[i] = slope_af_q[i] + slope_d_q[i]
        w_kin[i] = (s_kin - ad * x_rel_q[i] + c * rate_d_q[i]) + etax_q[i] * (s_tan - ad * eta_q[i])
    gust_q = np.zeros(0)
    if gust[0].shape[0] > 0:  # (without a gust the arithmetic above is untouched, to the bit)
        x_q = np.empty(n_q)
        for i in range(n_q):
            x_q[i] = x_piv + x_rel_q[i] * ca + eta_q[i] * sa
        gust_q = _gust_at(x_q, gust)
        for i in range(n_q):
            wg = gust_q[i]
            w_kin[i] = ((s_kin - wg * ca) - ad * x_rel_q[i] + c * rate_d_q[i]) + etax_q[i] * (
                (s_tan - wg * sa) - ad * eta_q[i])
    return Kinematics(eta_n, xn, zn, eta_q, etax_q, w_kin, s_tan, gust_q)


@njit(cache=True)
def _tev_position(p, wake, kin, body, dt):
    """Where the new TEV goes: ``tev_fraction`` of the way from the trailing edge to the last TEV,
    or ``tev_first_offset`` · U dt behind the TE for the first one (and, with ``keep_sides``, when
    the last TEV was swept back over the aerofoil)."""
    alpha, ca, sa, ad, h, hd, uf1, x_piv = body
    wx, wz, wg, wk, wb, wvx, wvz = wake
    n_nodes = kin.x_nodes.shape[0]
    x_te, z_te = kin.x_nodes[n_nodes - 1], kin.z_nodes[n_nodes - 1]
    i_t = _last_of(wk, _TEV)
    placed = False
    ptx, ptz = 0.0, 0.0
    if i_t >= 0:
        f = p.tev_fraction
        ptx = x_te + f * (wx[i_t] - x_te)
        ptz = z_te + f * (wz[i_t] - z_te)
        placed = True
        if p.keep_sides and (ptx - x_te) * ca - (ptz - z_te) * sa <= 0.0:
            placed = False
    if not placed:
        ptx = x_te + p.tev_first_offset * uf1 * dt
        ptz = z_te
    return ptx, ptz


@njit(cache=True)
def _lev_position(p, geom, deform, wake, kin, body, dt, lev_active, gust):
    """Where a new LEV goes: the fraction 1/``lev_divisor`` (``Scheme.lev_fraction``, by default a
    third) of the way from the leading edge to the last LEV while an episode of shedding goes on,
    else half a step of the flow's motion relative to the LE (the fluid there moving with the
    gust's w_g, if any)."""
    c = p.chord
    alpha, ca, sa, ad, h, hd, uf1, x_piv = body
    wx, wz, wg, wk, wb, wvx, wvz = wake
    x_le, z_le = kin.x_nodes[0], kin.z_nodes[0]
    i_l = _last_of(wk, _LEV)
    if lev_active and i_l >= 0:
        return x_le + (wx[i_l] - x_le) / p.lev_divisor, z_le + (wz[i_l] - z_le) / p.lev_divisor
    xr, er = geom[0][0], kin.eta_nodes[0]
    er_dot = c * deform[1][0]
    vx_le = -uf1 + ad * (-xr * sa + er * ca) + er_dot * sa
    vz_le = hd + ad * (-xr * ca - er * sa) + er_dot * ca
    if gust[0].shape[0] > 0:
        vz_le = vz_le - _gust_at(np.array([x_le]), gust)[0]
    return x_le - 0.5 * dt * vx_le, z_le - 0.5 * dt * vz_le


@njit(cache=True)
def _kelvin_lesp(p, grid, geom, deform, wake, kin, body, hist, dt, gust, pow4):
    """The new TEV and Kelvin's theorem (1×1); when |A_0| then exceeds LESP_crit, the new LEV and
    Kelvin with A_0 = ±LESP_crit (2×2). Returns :data:`Shedding`."""
    c, U = p.chord, p.u_ref
    alpha, ca, sa, ad, h, hd, uf1, x_piv = body
    a_prev, a_prev2, dt_prev, n_hist, gamma_le0, gamma_le_prev, gamma_removed, lev_active = hist
    wx, wz, wg, wk, wb, wvx, wvz = wake
    m = wx.shape[0]
    xn, zn, etax_q = kin.x_nodes, kin.z_nodes, kin.eta_x_q
    n_nodes = xn.shape[0]
    x_te, z_te = xn[n_nodes - 1], zn[n_nodes - 1]
    ptx, ptz = _tev_position(p, wake, kin, body, dt)

    # the plate cores of the wake and the new TEV (one call of numpy's pow for all), the existing
    # wake's velocity at the nodes (body axes), and A_n of the motion and the wake
    cx = np.empty(m + 1)
    cz = np.empty(m + 1)
    ck = np.empty(m + 1, dtype=np.int8)
    cx[:m], cz[:m], ck[:m] = wx, wz, wk
    cx[m], cz[m], ck[m] = ptx, ptz, _TEV
    c4_all = _plate_core4(p, cx, cz, ck, x_te, z_te, pow4, xn[0], zn[0])
    u_n, w_n, g_ind_wake = _wake_at_nodes(p, wx, wz, wg, c4_all[:m].copy(), xn, zn, ca, sa)
    a_base = _fourier_of(grid, u_n, w_n, etax_q, U, kin.w_kin)

    ub_t, a_t = _unit_influence(p, grid, ptx, ptz, c4_all[m], xn, zn, ca, sa, etax_q)
    s_free = pairwise_sum(wg) + gamma_removed
    k = math.pi * c * U
    gt, a = kelvin_tev(a_base, a_t, s_free, k)
    gl = 0.0

    shed = p.lesp_on and abs(a[0]) > p.lesp_crit
    ub_l = np.zeros(0)
    plx, plz = 0.0, 0.0
    status = OK
    det = math.nan
    if shed:
        plx, plz = _lev_position(p, geom, deform, wake, kin, body, dt, lev_active, gust)
        ub_l, a_l = _unit_influence(p, grid, plx, plz, p.c4_lev, xn, zn, ca, sa, etax_q)
        solvable, det, gt, gl, a = kelvin_tev_lev(a_base, a_t, a_l, s_free, math.copysign(p.lesp_crit, a[0]), k)
        if not solvable:
            status = SINGULAR
    if status == OK:
        for j in range(a.shape[0]):
            if not math.isfinite(a[j]):
                status = NOT_FINITE
    return Shedding(status, det, a, gt, gl, shed, ptx, ptz, plx, plz, u_n, ub_t, ub_l, g_ind_wake)


@njit(cache=True)
def _with_new_vortices(wake, sh, t1):
    """The wake with the new TEV (and LEV) appended, born at t1, with no convection velocity yet."""
    wx, wz, wg, wk, wb, wvx, wvz = wake
    m = wx.shape[0]
    n = m + (2 if sh.shed else 1)
    nx_ = np.empty(n)
    nz_ = np.empty(n)
    ng = np.empty(n)
    nk = np.empty(n, dtype=np.int8)
    nb_ = np.empty(n)
    nvx = np.empty(n)
    nvz = np.empty(n)
    nx_[:m] = wx
    nz_[:m] = wz
    ng[:m] = wg
    nk[:m] = wk
    nb_[:m] = wb
    nvx[:m] = wvx
    nvz[:m] = wvz
    nx_[m] = sh.tev_x
    nz_[m] = sh.tev_z
    ng[m] = sh.gamma_tev
    nk[m] = _TEV
    if sh.shed:
        nx_[m + 1] = sh.lev_x
        nz_[m + 1] = sh.lev_z
        ng[m + 1] = sh.gamma_lev
        nk[m + 1] = _LEV
    nb_[m:] = t1
    nvx[m:] = np.nan
    nvz[m:] = np.nan
    return WakeArrays(nx_, nz_, ng, nk, nb_, nvx, nvz)


@njit(cache=True)
def _load_coefficients(p, grid, geom, kin, body, hist, sh, dt, modal_w):
    """The load coefficients (cn, cs, cx_pressure, cl, cd, cm, ch) and the modal generalised forces
    C_Qj (one per row of ``modal_w``, the mode shapes at the quadrature points): the rates dA_n/dt
    and dΓ_LE/dt (BDF1/BDF2), then the pressure integral (or the closed forms, no modes)."""
    c, U = p.chord, p.u_ref
    alpha, ca, sa, ad, h, hd, uf1, x_piv = body
    a_prev, a_prev2, dt_prev, n_hist, gamma_le0, gamma_le_prev, gamma_removed, lev_active = hist
    a, gt, gl, shed = sh.a, sh.gamma_tev, sh.gamma_lev, sh.shed
    gamma_le = gamma_le0 + gl
    a_dot = _rate(a, a_prev, a_prev2, dt, dt_prev, n_hist, p.rate_order)
    gle_dot = 0.0
    if p.lev_pressure_correction:
        gle_dot = _rate_scalar(gamma_le, gamma_le0, gamma_le_prev, dt, dt_prev, n_hist, p.rate_order)
    n_nodes = kin.x_nodes.shape[0]
    u_total = np.empty(n_nodes)
    for i in range(n_nodes):
        u_total[i] = sh.u_nodes[i] + gt * sh.u_tev[i] + (gl * sh.u_lev[i] if shed else 0.0)
    u_q = grid[2] @ u_total
    if kin.gust_q.shape[0] > 0:  # the gust's chordwise velocity, − w_g sin α, with the free vortices'
        for i in range(u_q.shape[0]):
            u_q[i] = u_q[i] - kin.gust_q[i] * sa
    if p.closed_form:
        return closed_form_coefficients(grid[4], grid[6], grid[8], a, a_dot, gle_dot, uf1 * ca + hd * sa, u_q,
                                        ca, sa, c, U, p.pivot, p.cm_a1_coeff), np.zeros(0)
    n_q = kin.eta_q.shape[0]
    v_t = np.empty(n_q)
    for i in range(n_q):
        v_t[i] = kin.tangential - ad * kin.eta_q[i] + u_q[i]
    wdp = pressure_elements(grid[4], grid[5], grid[6], grid[7], a, a_dot, gle_dot, v_t, kin.eta_x_q, c, U)
    coef = coefficients_of(wdp, kin.eta_x_q, grid[8], geom[7], a, ca, sa, c, U, p.pivot)
    return coef, generalised_forces(wdp, modal_w, c, U)


@njit(cache=True)
def _bound_sheet(p, grid, geom, deform, body, a):
    """The bound sheet lumped into panel vortices at the panel midpoints: (x, z, Γ)."""
    c, U = p.chord, p.u_ref
    alpha, ca, sa, ad, h, hd, uf1, x_piv = body
    _, xp, zp = _camber_points(geom[2], geom[5], deform[5], c, ca, sa, x_piv, h)
    gp = grid[3] @ a
    for i in range(gp.shape[0]):
        gp[i] = c * U * gp[i]
    return xp, zp, gp


@njit(cache=True)
def _modal_deform(table, qq, n_n, n_q, n_p):
    """The six ``deform`` arrays of modal camber: ``table`` holds φ_j at the nodes, the quadrature
    points and the panels, then φ_j' at the quadrature points (one row a mode); ``qq`` = [q; q̇]."""
    m = table.shape[0]
    eta_n, rate_n = np.empty(n_n), np.empty(n_n)
    eta_q, slope_q, rate_q = np.empty(n_q), np.empty(n_q), np.empty(n_q)
    eta_p = np.empty(n_p)
    for i in range(n_n):
        e = 0.0
        r = 0.0
        for j in range(m):
            e += qq[0, j] * table[j, i]
            r += qq[1, j] * table[j, i]
        eta_n[i] = e
        rate_n[i] = r
    for i in range(n_q):
        e = 0.0
        r = 0.0
        sl = 0.0
        for j in range(m):
            e += qq[0, j] * table[j, n_n + i]
            r += qq[1, j] * table[j, n_n + i]
            sl += qq[0, j] * table[j, n_n + n_q + n_p + i]
        eta_q[i] = e
        rate_q[i] = r
        slope_q[i] = sl
    for i in range(n_p):
        e = 0.0
        for j in range(m):
            e += qq[0, j] * table[j, n_n + n_q + i]
        eta_p[i] = e
    return eta_n, rate_n, eta_q, slope_q, rate_q, eta_p


@njit(cache=True)
def _solve(p, grid, geom, wake, body, deform, hist, dt, t1, want_loads, with_velocities, gust, pow4, modal):
    """Kinematics, Kelvin/LESP, shedding, loads and (serial direct pass) the convection velocities
    of one sub-step; returns :data:`Solved`.

    ``grid`` (project, project_nodes, interp, panel_circ, gamma_sin, circ, weight_q, sin_q, xc_q);
    ``geom`` (x_rel_nodes, x_rel_q, x_rel_panel, eta_af_nodes, eta_af_q, eta_af_panel, slope_af_q,
    force_weight_q, panel_core4); ``wake`` (x, z, gamma, kind, birth, vx, vz) at the start;
    ``body`` (α, cos α, sin α, α̇, h, ḣ, U_forward, x_pivot) at t1 = t + dt; ``deform`` (η_def/c, ∂η_def/∂t/c
    at the nodes; η_def/c, ∂η_def/∂x, ∂η_def/∂t/c at the quadrature points; η_def/c at the panels);
    ``hist`` (a_prev, a_prev2, dt_prev, n_hist, Γ_LE, Γ_LE,prev, Γ_removed, lev_active);
    ``with_velocities``: whether to compute the free vortices' convection velocities here (the
    serial direct pass) or leave them to the caller (empty vx, vz: fast summation, or the parallel
    pass, which is called from Python only; see :mod:`~ldvm_cosim.aero.kernels`);
    ``gust`` the gust field at t1 (gx, gw, gm, w_up; empty arrays: none; see :func:`_gust_at`); ``modal``
    (weights, table, qq): the mode shapes φ_j at the quadrature points for C_Qj, shape (n_modes, n_q)
    (no rows without modes), and, when the deformation is modal camber alone, the table of the
    shapes and [q; q̇] from which ``deform`` is computed here (:func:`_modal_deform`; no rows
    otherwise: ``deform`` is used as given).
    """
    modal_w, table, qq = modal
    if table.shape[0] > 0:
        deform = _modal_deform(table, qq, geom[0].shape[0], geom[1].shape[0], geom[2].shape[0])
    kin = _kinematics(p, geom, deform, body, gust)
    sh = _kelvin_lesp(p, grid, geom, deform, wake, kin, body, hist, dt, gust, pow4)
    new = _with_new_vortices(wake, sh, t1)
    gamma_le = hist[4] + sh.gamma_lev
    coef = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0)
    q_force = np.zeros(0)
    if want_loads and sh.status == OK:
        coef, q_force = _load_coefficients(p, grid, geom, kin, body, hist, sh, dt, modal_w)
    xp, zp, gp = _bound_sheet(p, grid, geom, deform, body, sh.a)
    m = wake[0].shape[0]
    n = new.x.shape[0]
    g_ind = np.empty(n)
    g_ind[:m] = sh.gamma_inducing
    g_ind[m:] = _inducing(p, new.x[m:], new.gamma[m:], kin.x_nodes[kin.x_nodes.shape[0] - 1])
    vx = np.zeros(0)
    vz = np.zeros(0)
    wall = _wall_points(p, new, m, kin, geom, deform, body)
    if with_velocities and sh.status == OK:  # one pass over all sources: the free vortices, then the panels
        sx, sz, sg, sc = convection_sources(new.x, new.z, g_ind, xp, zp, gp, free_core4(p, new.birth, t1), geom[8])
        vx, vz = induce(new.x, new.z, sx, sz, sg, sc)
        if wall[0].shape[0] > 0:
            ux, uz = induce(wall[2], wall[3], sx, sz, sg, sc)
            vx, vz = _off_the_wall(wall, vx, vz, ux, uz, gust)
    return Solved(sh.status, sh.det, new, sh.a, sh.gamma_tev, sh.gamma_lev, sh.shed, gamma_le, coef,
                  kin.x_nodes, kin.z_nodes, kin.eta_nodes, kin.eta_x_q, xp, zp, gp, g_ind, vx, vz, q_force, wall)


@njit(cache=True)
def _wall_points(p, new, m, kin, geom, deform, body):
    """The vortices (of the ``m`` that existed before the step) within ``Params.wall_reach`` of the
    camber line, and the wall beneath them (:func:`~ldvm_cosim.aero.penetration.near_wall_points`),
    at the pose of t1; none when ``Scheme.near_wall`` is "mirror" (``wall_reach`` 0)."""
    alpha, ca, sa, ad, h, hd, uf1, x_piv = body
    on = p.wall_reach > 0.0
    rate = np.empty(geom[0].shape[0] if on else 0)  # not read when off (no vortex is looked at)
    for i in range(rate.shape[0]):
        rate[i] = p.chord * deform[1][i]
    return near_wall_points(new.x, new.z, m if on else 0, geom[0], kin.eta_nodes, rate, ca, sa, x_piv, h, ad, hd,
                            uf1, p.wall_reach)


@njit(cache=True)
def _off_the_wall(wall, vx, vz, ux, uz, gust):
    """The convection velocities with the flux through the wall taken off near it
    (:func:`~ldvm_cosim.aero.penetration.take_off_wall_flux`); ``ux, uz`` the induced velocity at the
    wall points, to which the gust's w_g there is added (the gust moves the vortices too)."""
    idx, weight, px, pz, vpx, vpz, nx, nz = wall
    if gust[0].shape[0] > 0:
        wg = _gust_at(px, gust)
        uz = uz + wg
    return take_off_wall_flux(vx, vz, idx, weight, ux, uz, vpx, vpz, nx, nz)


@njit(cache=True)
def _convect(p, grid, new, vx, vz, dt, dt_prev, m_old, x0, z0, before, after, check_sides,
             xn, zn, ca, sa, etax_q, a, a_prev, gust, pow4):
    """Move the free vortices by one sub-step, keep them off the plate, manage the far wake.

    ``new``: the wake arrays after :func:`solve` (old vortices first, ``m_old`` of them, at x0, z0
    before the step); ``vx, vz`` their induced velocities; ``before``/``after``: the aerofoil's pose
    (x_rel, η, cos α, sin α, x_pivot, h) at the start and the end of the step; ``check_sides``:
    whether to mirror vortices that crossed it; ``gust``: the gust field (:func:`_gust_at`), whose
    w_g at each vortex is added to its vertical velocity (also in the velocity kept for the next
    Adams–Bashforth step). Returns :data:`Convected`.
    """
    nx_, nz_, ng, nk, nb_, nvx, nvz = new
    n = nx_.shape[0]
    if gust[0].shape[0] > 0 and n > 0:
        wg = _gust_at(nx_, gust)
        vz_g = np.empty(n)
        for i in range(n):
            vz_g[i] = vz[i] + wg[i]
        vz = vz_g
    if p.ab2 or p.ab2_lev:
        r = dt / dt_prev if dt_prev > 0 else 0.0
        ex = np.empty(n)
        ez = np.empty(n)
        for i in range(n):
            # AB2 with a velocity from the last step (one mask for x and z), for the kinds that use it
            if math.isfinite(nvx[i]) and (p.ab2_lev if nk[i] == _LEV else p.ab2):
                ex[i] = (1.0 + 0.5 * r) * vx[i] - 0.5 * r * nvx[i]
                ez[i] = (1.0 + 0.5 * r) * vz[i] - 0.5 * r * nvz[i]
            else:  # shed in this step (or merged from one), or a kind convected by Euler
                ex[i] = vx[i]
                ez[i] = vz[i]
    else:
        ex, ez = vx, vz
    if p.frozen or p.frozen_lev:  # a frozen kind stays where it was shed (inertial frame)
        fx = np.empty(n)
        fz = np.empty(n)
        for i in range(n):
            still = p.frozen_lev if nk[i] == _LEV else p.frozen
            fx[i] = 0.0 if still else ex[i]
            fz[i] = 0.0 if still else ez[i]
        ex, ez = fx, fz
    x1 = np.empty(n)
    z1 = np.empty(n)
    for i in range(n):
        x1[i] = nx_[i] + dt * ex[i]
        z1[i] = nz_[i] + dt * ez[i]
    if check_sides and m_old > 0:
        # the vortices that existed before this step: none may have passed through the aerofoil
        b_xrel, b_eta, b_ca, b_sa, b_xp, b_h = before
        a_xrel, a_eta, a_ca, a_sa, a_xp, a_h = after
        xs = x1[:m_old]
        zs = z1[:m_old]
        mirror_crossed(x0, z0, b_xrel, b_eta, b_ca, b_sa, b_xp, b_h, xs, zs, a_xrel, a_eta, a_ca, a_sa, a_xp, a_h)
    a_h0 = a
    a_h1 = a_prev
    removed = 0.0
    x, z, g, kind, birth, mvx, mvz = x1, z1, ng, nk, nb_, vx, vz
    if p.remove_on or p.merge_on or p.lev_merge_on:
        x_te, z_te = xn[xn.shape[0] - 1], zn[zn.shape[0] - 1]
        x, z, g, kind, birth, mvx, mvz, removed, _, was, now = manage(
            x1, z1, ng, nk, nb_, vx, vz, x_te, z_te, p.remove_on, p.fade_outer, p.merge_on, p.merge_start, p.merge_tol,
            p.chord, p.lev_merge_on, p.lev_merge_tol, xn[0], zn[0])
        if was[0].shape[0] > 0:
            # Merging changed the wake between two steps; shift the Fourier history by the change
            # it makes on the plate, so that dA/dt (the added-mass pressure) sees no artificial jump.
            # Removal needs no shift: a vortex is removed only where the fade has already taken
            # what it induces to zero.
            shift = _merge_shift(p, grid, was, now, xn, zn, ca, sa, etax_q, pow4)
            a_h0 = np.empty(a.shape[0])
            a_h1 = np.empty(a.shape[0])
            for j in range(a.shape[0]):
                a_h0[j] = a[j] + shift[j]
                a_h1[j] = a_prev[j] + shift[j]
    return Convected(WakeArrays(x, z, g, kind, birth, mvx, mvz), a_h0, a_h1, removed)


@njit(cache=True)
def _counts(kind):
    """(number of TEVs, number of LEVs) of a wake's ``kind`` array."""
    n_lev = 0
    for k in kind:
        if k == _LEV:
            n_lev += 1
    return kind.shape[0] - n_lev, n_lev


# ------------------------------------------------------------------------------ entry points
# Called from Python. ``pt`` is the run's Params as a plain tuple: numba types a plain tuple in C
# when a call is dispatched, a namedtuple in Python (several times slower per call).
@njit(cache=True)
def solve(pt, grid, geom, wake, body, deform, hist, dt, t1, want_loads, with_velocities, gust, pow4, modal):
    """The first half of a sub-step, :func:`_solve`, called from Python.

    The caller convects: fast summation, or the parallel direct pass.

    Parameters
    ----------
    pt : tuple
        The run's :data:`Params` as a plain tuple.
    grid, geom, wake, body, deform, hist, dt, t1, want_loads, with_velocities, gust, pow4, modal
        As in :func:`_solve`.

    Returns
    -------
    Solved
        See :data:`Solved`.
    """
    return _solve(Params(*pt), grid, geom, wake, body, deform, hist, dt, t1, want_loads, with_velocities, gust,
                  pow4, modal)


@njit(cache=True)
def convect(pt, grid, new, vx, vz, dt, dt_prev, m_old, x0, z0, before, after, check_sides,
            xn, zn, ca, sa, etax_q, a, a_prev, gust, pow4):
    """The second half of a sub-step, :func:`_convect`, called from Python.

    Parameters
    ----------
    pt : tuple
        The run's :data:`Params` as a plain tuple.
    grid, new, vx, vz, dt, dt_prev, m_old, x0, z0, before, after, check_sides, xn, zn, ca, sa, etax_q, a, a_prev, gust, pow4
        As in :func:`_convect`.

    Returns
    -------
    Convected
        See :data:`Convected`.
    """
    return _convect(Params(*pt), grid, new, vx, vz, dt, dt_prev, m_old, x0, z0, before, after, check_sides,
                    xn, zn, ca, sa, etax_q, a, a_prev, gust, pow4)


@njit(cache=True)
def advance(pt, grid, geom, wake, body, deform, hist, dt, t1, want_loads, check_sides, before, x_rel_nodes, gust,
            pow4, modal):
    """One whole sub-step in one call when the convection velocities come from the serial direct pass.

    :func:`_solve` then :func:`_convect`.

    Parameters
    ----------
    pt : tuple
        The run's :data:`Params` as a plain tuple.
    grid, geom, wake, body, deform, hist, dt, t1, want_loads, gust, pow4, modal
        As in :func:`_solve`.
    check_sides : bool
        Whether to mirror vortices that crossed the plate (:func:`_convect`).
    before : tuple
        The aerofoil's pose at the start of the step, as in :func:`_convect`.
    x_rel_nodes : ndarray
        x − x_p at the nodes [length], for the pose at the end.

    Returns
    -------
    tuple
        The fields of :data:`SubStep` as a plain tuple, the wake too (:func:`step` names them:
        numba hands a plain tuple to Python at once, a namedtuple by looking its class up at every
        call). When the ``status`` is not ``OK`` the wake is returned unmoved and nothing else is
        meaningful.
    """
    p = Params(*pt)
    s = _solve(p, grid, geom, wake, body, deform, hist, dt, t1, want_loads, True, gust, pow4, modal)
    n_tev, n_lev = _counts(s.wake.kind)
    if s.status != OK:
        w = s.wake
        return (s.status, s.det, (w.x, w.z, w.gamma, w.kind, w.birth, w.vx, w.vz), s.a, s.a, s.a, 0.0, s.gamma_tev,
                s.gamma_lev, s.shed, s.gamma_le, s.coef, s.eta_nodes, n_tev, n_lev, s.q_force)
    alpha, ca, sa, ad, h, hd, uf1, x_piv = body
    after = (x_rel_nodes, s.eta_nodes, ca, sa, x_piv, h)
    cv = _convect(p, grid, s.wake, s.vx, s.vz, dt, hist[2], wake[0].shape[0], wake[0], wake[1], before, after,
                  check_sides, s.x_nodes, s.z_nodes, ca, sa, s.eta_x_q, s.a, hist[0], gust, pow4)
    w = cv.wake
    return (s.status, s.det, (w.x, w.z, w.gamma, w.kind, w.birth, w.vx, w.vz), s.a, cv.a_hist0, cv.a_hist1,
            cv.removed, s.gamma_tev, s.gamma_lev, s.shed, s.gamma_le, s.coef, s.eta_nodes, n_tev, n_lev, s.q_force)


def step(pt, grid, geom, wake, body, deform, hist, dt, t1, want_loads, check_sides, before, x_rel_nodes,
         fast_summation, core, panel_core4, gust, modal):
    """One sub-step, whatever the wake's size.

    Small and medium wakes: :func:`advance`, one compiled call. Large wakes: :func:`solve`, then the
    convection velocities from Python (the FMM above ``fast_summation`` vortices, else the parallel
    direct pass), then :func:`convect`.

    Parameters
    ----------
    pt : tuple
        The run's :data:`Params` as a plain tuple.
    grid, geom, wake, body, deform, hist, dt, t1, want_loads, check_sides, before, x_rel_nodes
        As in :func:`advance`.
    fast_summation : int or None
        Above this many free vortices the FMM is used; None: never.
    core : float
        The wake's core radius [length], for the FMM.
    panel_core4 : ndarray
        r_c⁴ of the panel vortices [length⁴].
    gust : tuple
        The gust field at t1, (gx, gw, gm, w_up) as :func:`_gust_at` takes it (float64 arrays, a
        float); empty arrays for no gust, which leaves every result bit for bit as without the
        argument.
    modal : tuple
        As in :func:`_solve` (C_Qj's weights; the modal table and [q; q̇]).

    Returns
    -------
    SubStep
        See :data:`SubStep` and :func:`advance`.
    """
    m_max = wake[0].shape[0] + 2  # at most: the wake, a TEV and an LEV
    fs = fast_summation
    if (fs is None or m_max <= fs) and not runs_parallel(m_max, m_max + panel_core4.shape[0]):
        return SubStep._make(advance(pt, grid, geom, wake, body, deform, hist, dt, t1, want_loads, check_sides,
                                     before, x_rel_nodes, gust, POW4, modal))
    s = solve(pt, grid, geom, wake, body, deform, hist, dt, t1, want_loads, False, gust, POW4, modal)
    n_tev, n_lev = _counts(s.wake.kind)
    if s.status != OK:
        return SubStep(s.status, s.det, s.wake, s.a, s.a, s.a, 0.0, s.gamma_tev, s.gamma_lev, s.shed, s.gamma_le,
                       s.coef, s.eta_nodes, n_tev, n_lev, s.q_force)
    new = s.wake
    near_wall = s.wall[0].shape[0] > 0  # the field's flux through the wall to take off (Scheme.near_wall)
    sources = None  # every source in one set of arrays, the free vortices then the panels (both cores)
    if not (fs is not None and new.x.shape[0] > fs) or near_wall:
        sources = convection_sources(new.x, new.z, s.gamma_inducing, s.panel_x, s.panel_z, s.panel_gamma,
                                     free_core4(Params(*pt), new.birth, t1), panel_core4)
    if fs is not None and new.x.shape[0] > fs:  # the FMM, then the bound sheet directly
        vx, vz = fmm_self_induced_velocity(new.x, new.z, s.gamma_inducing, core)
        bx, bz = induced_velocity(new.x, new.z, s.panel_x, s.panel_z, s.panel_gamma, panel_core4)
        vx += bx
        vz += bz
    else:  # one pass over all sources
        vx, vz = induced_velocity(new.x, new.z, *sources)
    if near_wall:
        ux, uz = induced_velocity(s.wall[2], s.wall[3], *sources)
        vx, vz = _off_the_wall(s.wall, vx, vz, ux, uz, gust)
    alpha, ca, sa, ad, h, hd, uf1, x_piv = body
    after = (x_rel_nodes, s.eta_nodes, ca, sa, x_piv, h)
    cv = convect(pt, grid, new, vx, vz, dt, hist[2], wake[0].shape[0], wake[0], wake[1], before, after, check_sides,
                 s.x_nodes, s.z_nodes, ca, sa, s.eta_x_q, s.a, hist[0], gust, POW4)
    return SubStep(s.status, s.det, cv.wake, s.a, cv.a_hist0, cv.a_hist1, cv.removed, s.gamma_tev, s.gamma_lev,
                   s.shed, s.gamma_le, s.coef, s.eta_nodes, n_tev, n_lev, s.q_force)


def cache_is_warm() -> bool:
    """Whether numba's cache on disk already holds the compiled sub-step.

    Returns
    -------
    bool
        False means that the first step will compile it (once); a progress display can say so.
        It reads numba's cache bookkeeping, so it answers True (say nothing) whenever it cannot
        tell.
    """
    try:
        return all(os.path.exists(f._cache._cache_file._index_path) for f in (advance, solve, convect))
    except Exception:  # pragma: no cover - another numba's internals
        return True
