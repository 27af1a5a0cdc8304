"""Far-wake management for long runs: removal and merging of distant free vortices.

Both keep Kelvin's theorem exact:

* **Removal** — a vortex farther than ``remove_beyond`` = R chords downstream of the trailing edge
  (its x minus the TE's x, in the inertial frame where the foil moves in −x) fades out: the
  circulation it induces with is Γ·w, w falling smoothly (a cubic smoothstep) from 1 at R to 0 at
  R(1 + fade). Beyond that it leaves the simulation and its circulation is added to the solver's
  ``gamma_removed``. Kelvin's theorem always uses the full Γ, so it stays exact; the plate sees the far
  wake vanish gradually instead of a jump (a jump makes the Kutta condition shed a spurious TEV).
* **Merging** — beyond ``merge_beyond`` chords, a vortex is merged into its predecessor of the same
  kind (TEV/LEV) and sign in shedding order when Spalart's (1988) criterion holds:

      |Γ_a Γ_b| / |Γ_a + Γ_b| · |r_a − r_b| / (D0 + d)^{3/2}  <  tol · U c^{1/2},

  with d the distance of the pair's centroid from the trailing edge and D0 = c. The merged vortex
  carries Γ_a + Γ_b at the circulation-weighted centroid (the first moment of circulation is kept),
  the circulation-weighted convection velocity (for the Adams–Bashforth history) and the earlier
  birth time. The circulation is unchanged, so nothing enters ``gamma_removed``.

* **Amalgamation of the LEVs** (``Scheme.lev_merge_tolerance``, off by default) — the same
  criterion applied to the LEVs wherever they are, d measured from the leading edge: the elements
  of a leading-edge shear layer whose union changes little of what they induce are joined into one,
  keeping their circulation and its first moment (the linear impulse) exactly. It is a regularising
  choice of the LEV sheet, not wake management: it runs whenever the scheme asks for it.

Merging is a single pass in shedding order (compiled), so its cost is linear in the wake size.
:func:`manage` is the compiled entry the sub-step calls; :func:`manage_wake` applies it to a
:class:`~ldvm_cosim.aero.wake.Wake` from Python (the documented entry for a wake given by hand).
:func:`manage` also returns the vortices a merge changed, as they were and as they are: what the
plate sees of the merge is their difference alone (the solver shifts its Fourier history by it).

References
----------
P. R. Spalart, "Vortex methods for separated flows", NASA TM 100068 (1988): the merging criterion.
"""

from __future__ import annotations

import math

import numpy as np

from .summation import pairwise_sum
from .wake import Wake
from .jit import njit

__all__ = ["manage_wake", "manage", "fade", "thresholds"]


@njit(cache=True)
def fade(gamma, x, x_te, outer, width):
    """The circulation each vortex induces with: Γ·w, w a cubic smoothstep of the distance from the TE.

    Parameters
    ----------
    gamma : ndarray of float64
        Circulations Γ [length²/time], clockwise positive.
    x : ndarray of float64
        Inertial x of the vortices [length], downstream positive.
    x_te : float
        Inertial x of the trailing edge [length].
    outer : float
        R(1 + fade) [length], where w reaches 0 (R = ``remove_beyond`` × chord).
    width : float
        R·fade [length], the length over which w falls.

    Returns
    -------
    ndarray of float64
        Γ·w with s = clip((outer − (x − x_TE)) / width, 0, 1) and w = s²(3 − 2s): w = 1 up to
        ``outer − width`` downstream of the TE and 0 from ``outer`` on.
    """
    out = np.empty(x.shape[0])
    for i in range(x.shape[0]):
        s = min(max((outer - (x[i] - x_te)) / width, 0.0), 1.0)
        out[i] = gamma[i] * (s * s * (3.0 - 2.0 * s))
    return out


@njit(cache=True)
def _merge_pass(x, z, g, kind, birth, vx, vz, x_te, on, ref_x, ref_z, start_dx, tol_v, d0):
    """One merging pass in shedding order, in place in (x, z, g, birth, vx, vz); returns (keep, grew).

    Settings per kind k (0 TEV, 1 LEV): a vortex of kind k is a candidate when ``on[k]`` and it lies
    beyond ``start_dx[k]`` downstream of the TE (x − x_TE > start_dx[k]). Each candidate is merged into
    the current accumulator of its kind when the two have the same sign and Spalart's criterion holds,
    with ``tol_v[k]`` = tol·U·√c, D0 = ``d0`` and d the distance of the pair's centroid from the
    reference point (``ref_x[k]``, ``ref_z[k]``): the trailing edge for the far wake, the leading edge
    for the LEVs' amalgamation. Otherwise it becomes the accumulator. ``keep`` marks the vortices that
    remain, ``grew`` the accumulators that took in another vortex. The merged velocity is NaN when
    either velocity is (no Adams–Bashforth history yet).
    """
    n = x.shape[0]
    keep = np.ones(n, dtype=np.bool_)
    grew = np.zeros(n, dtype=np.bool_)  # the accumulators that took in another vortex
    last = np.full(2, -1, dtype=np.int64)  # index of the current accumulator per kind
    for i in range(n):
        k = kind[i]
        if not on[k] or x[i] - x_te <= start_dx[k]:
            continue
        j = last[k]
        if j >= 0 and g[j] * g[i] > 0.0:
            gs = g[j] + g[i]
            cx = (g[j] * x[j] + g[i] * x[i]) / gs
            cz = (g[j] * z[j] + g[i] * z[i]) / gs
            dist = math.sqrt((x[j] - x[i]) ** 2 + (z[j] - z[i]) ** 2)
            d = math.sqrt((cx - ref_x[k]) ** 2 + (cz - ref_z[k]) ** 2)
            crit = abs(g[j] * g[i]) / abs(gs) * dist / (d0 + d) ** 1.5
            if crit < tol_v[k]:
                if math.isfinite(vx[j]) and math.isfinite(vx[i]):
                    vx[j] = (g[j] * vx[j] + g[i] * vx[i]) / gs
                    vz[j] = (g[j] * vz[j] + g[i] * vz[i]) / gs
                else:
                    vx[j] = np.nan
                    vz[j] = np.nan
                x[j] = cx
                z[j] = cz
                g[j] = gs
                birth[j] = min(birth[j], birth[i])
                keep[i] = False
                grew[j] = True
                continue
        last[k] = i
    return keep, grew


@njit(cache=True)
def _kept(mask, x, z, g, kind):
    """The entries of (x, z, Γ, kind) where ``mask`` holds (one pass)."""
    n = 0
    for i in range(mask.shape[0]):
        if mask[i]:
            n += 1
    ox, oz, og = np.empty(n), np.empty(n), np.empty(n)
    ok = np.empty(n, dtype=np.int8)
    k = 0
    for i in range(mask.shape[0]):
        if mask[i]:
            ox[k], oz[k], og[k], ok[k] = x[i], z[i], g[i], kind[i]
            k += 1
    return ox, oz, og, ok


@njit(cache=True)
def _kept_wake(mask, x, z, g, kind, birth, vx, vz):
    """The wake arrays (x, z, Γ, kind, birth, vx, vz) where ``mask`` holds."""
    ox, oz, og, ok = _kept(mask, x, z, g, kind)
    n = ox.shape[0]
    ob, ovx, ovz = np.empty(n), np.empty(n), np.empty(n)
    k = 0
    for i in range(mask.shape[0]):
        if mask[i]:
            ob[k], ovx[k], ovz[k] = birth[i], vx[i], vz[i]
            k += 1
    return ox, oz, og, ok, ob, ovx, ovz


@njit(cache=True)
def manage(x, z, g, kind, birth, vx, vz, x_te, z_te, remove_on, remove_at, merge_on, merge_start, merge_tol, chord,
           lev_merge_on=False, lev_merge_tol=0.0, x_le=0.0, z_le=0.0):
    """Removal then merging of the far wake (the compiled entry the sub-step calls).

    Parameters
    ----------
    x, z, g, kind, birth, vx, vz : ndarray
        The wake's arrays (see :class:`~ldvm_cosim.aero.wake.Wake`); they are not modified.
    x_te, z_te : float
        Inertial position of the trailing edge [length].
    remove_on : bool
        Whether removal is on.
    remove_at : float
        Vortices with x − x_TE ≥ ``remove_at`` [length] are removed (R(1 + fade), where their fade
        reaches 0).
    merge_on : bool
        Whether merging is on.
    merge_start : float
        Merging applies beyond ``merge_start`` [length] downstream of the TE.
    merge_tol : float
        tol·U·√c of Spalart's criterion [length^{3/2}/time].
    chord : float
        c [length], also D0 of the criterion.
    lev_merge_on : bool, optional
        Whether the LEVs are amalgamated wherever they are (``Scheme.lev_merge_tolerance``): each LEV
        merges into its predecessor by the same criterion, with d measured from the leading edge and
        ``lev_merge_tol`` for tol·U·√c; the far-wake settings then apply to the TEVs alone.
    lev_merge_tol : float, optional
        tol·U·√c of the LEVs' criterion [length^{3/2}/time].
    x_le, z_le : float, optional
        Inertial position of the leading edge [length].

    Returns
    -------
    x, z, g, kind, birth, vx, vz : ndarray
        The wake arrays after removal and merging.
    removed : float
        The circulation removed [length²/time].
    changed : bool
        Whether anything changed.
    was : tuple of ndarray
        (x, z, Γ, kind) of the vortices that merging changed, as they were: every vortex merged into
        another, and each vortex that took one in, before it did.
    now : tuple of ndarray
        (x, z, Γ, kind) of those that took one in, as they are.

    Notes
    -----
    The wake after merging is the wake before it minus ``was`` plus ``now``. (A removed vortex is
    in neither: beyond ``remove_at`` the fade has already taken its induced velocity to zero.)
    """
    removed = 0.0
    changed = False
    if remove_on and x.shape[0] > 0:
        far = np.empty(x.shape[0], dtype=np.bool_)
        for i in range(x.shape[0]):
            far[i] = (x[i] - x_te) >= remove_at
        if far.any():
            removed = pairwise_sum(g[far])
            x, z, g, kind, birth, vx, vz = _kept_wake(np.logical_not(far), x, z, g, kind, birth, vx, vz)
            changed = True
    if (merge_on or lev_merge_on) and x.shape[0] > 1:
        xm, zm, gm, bm, vxm, vzm = x.copy(), z.copy(), g.copy(), birth.copy(), vx.copy(), vz.copy()
        on = np.array([merge_on, merge_on or lev_merge_on])
        ref_x, ref_z = np.array([x_te, x_te]), np.array([z_te, z_te])
        start = np.array([merge_start, merge_start])
        tol = np.array([merge_tol, merge_tol])
        if lev_merge_on:  # the LEVs: everywhere, from the leading edge, with their own tolerance
            ref_x[1], ref_z[1], start[1], tol[1] = x_le, z_le, -np.inf, lev_merge_tol
        keep, grew = _merge_pass(xm, zm, gm, kind, bm, vxm, vzm, x_te, on, ref_x, ref_z, start, tol, chord)
        if not keep.all():
            was = _kept(np.logical_or(np.logical_not(keep), grew), x, z, g, kind)
            now = _kept(grew, xm, zm, gm, kind)
            x, z, g, kind, birth, vx, vz = _kept_wake(keep, xm, zm, gm, kind, bm, vxm, vzm)
            return x, z, g, kind, birth, vx, vz, removed, True, was, now
    none = (np.empty(0), np.empty(0), np.empty(0), np.empty(0, dtype=np.int8))
    return x, z, g, kind, birth, vx, vz, removed, changed, none, none


def thresholds(settings, chord: float, u_ref: float) -> dict:
    """The distances and the tolerance of ``settings`` in the solver's units.

    Parameters
    ----------
    settings : ldvm_cosim.aero.config.WakeManagement
        ``remove_beyond``, ``merge_beyond`` (chords, or None: off), ``fade`` and ``merge_tolerance``.
    chord : float
        c [length].
    u_ref : float
        U [length/time].

    Returns
    -------
    dict
        ``remove_on``, ``outer`` = R(1 + fade), ``width`` = R·fade (R = ``remove_beyond`` × c),
        ``merge_on``, ``merge_start`` = ``merge_beyond`` × c and ``merge_tol`` = tol·U·√c, as
        :func:`fade` and :func:`manage` take them.
    """
    r = (settings.remove_beyond or 0.0) * chord
    return {"remove_on": settings.remove_beyond is not None, "outer": r * (1.0 + settings.fade),
            "width": r * settings.fade, "merge_on": settings.merge_beyond is not None,
            "merge_start": (settings.merge_beyond or 0.0) * chord,
            "merge_tol": settings.merge_tolerance * u_ref * math.sqrt(chord)}


def manage_wake(wake: Wake, x_te: float, z_te: float, settings, chord: float, u_ref: float) -> tuple[Wake, float]:
    """Apply removal and merging to a :class:`~ldvm_cosim.aero.wake.Wake`.

    Parameters
    ----------
    wake : Wake
        The free vortices.
    x_te, z_te : float
        Inertial position of the trailing edge [length].
    settings : ldvm_cosim.aero.config.WakeManagement
        The removal and merging settings (see :func:`thresholds`).
    chord : float
        c [length].
    u_ref : float
        U [length/time].

    Returns
    -------
    wake : Wake
        The new wake (the same object if nothing changed).
    removed : float
        The circulation removed from it [length²/time].
    """
    t = thresholds(settings, chord, u_ref)
    *arrays, removed, changed, _, _ = manage(wake.x, wake.z, wake.gamma, wake.kind, wake.birth, wake.vx, wake.vz,
                                             float(x_te), float(z_te), t["remove_on"], t["outer"], t["merge_on"],
                                             t["merge_start"], t["merge_tol"], float(chord))
    return (Wake(*arrays) if changed else wake), removed
