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

Merging is a single pass in shedding order (compiled), so its cost is linear in the wake size.
"""

from __future__ import annotations

import math

import numba as nb
import numpy as np

from .summation import pairwise_sum
from .wake import Wake

__all__ = ["manage_wake", "manage", "fade", "thresholds"]


@nb.njit(cache=True)
def fade(gamma, x, x_te, outer, width):
    """The circulation each vortex induces with: Γ·w, w the smoothstep of s = clip((outer − (x − x_TE))
    / width, 0, 1), w = s²(3 − 2s): 1 up to ``outer − width`` downstream of the TE, 0 from ``outer`` on
    (``outer`` = R(1 + fade), ``width`` = R·fade, R = ``remove_beyond`` × chord)."""
    out = np.empty(x.shape[0])
    for i in range(x.shape[0]):
        s = min(max((outer - (x[i] - x_te)) / width, 0.0), 1.0)
        out[i] = gamma[i] * (s * s * (3.0 - 2.0 * s))
    return out


@nb.njit(cache=True)
def _merge_pass(x, z, g, kind, birth, vx, vz, x_te, z_te, start_dx, tol_v, d0):
    n = x.shape[0]
    keep = np.ones(n, dtype=np.bool_)
    last = np.full(2, -1, dtype=np.int64)  # index of the current accumulator per kind
    for i in range(n):
        if x[i] - x_te <= start_dx:
            continue
        k = kind[i]
        j = last[k]
        if j >= 0 and g[j] * g[i] > 0.0:
            gs = g[j] + g[i]
            cx = (g[j] * x[j] + g[i] * x[i]) / gs
            cz = (g[j] * z[j] + g[i] * z[i]) / gs
            dist = math.sqrt((x[j] - x[i]) ** 2 + (z[j] - z[i]) ** 2)
            d = math.sqrt((cx - x_te) ** 2 + (cz - z_te) ** 2)
            crit = abs(g[j] * g[i]) / abs(gs) * dist / (d0 + d) ** 1.5
            if crit < tol_v:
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
                continue
        last[k] = i
    return keep


@nb.njit(cache=True)
def manage(x, z, g, kind, birth, vx, vz, x_te, z_te, remove_on, remove_at, merge_on, merge_start, merge_tol, chord):
    """Removal (x − x_TE ≥ ``remove_at``) then merging (beyond ``merge_start``, Spalart's criterion
    with ``merge_tol`` = tol·U·√c): the wake arrays after it, the circulation removed, and whether
    anything changed. The inputs are not modified."""
    removed = 0.0
    changed = False
    if remove_on and x.shape[0] > 0:
        far = np.empty(x.shape[0], dtype=np.bool_)
        for i in range(x.shape[0]):
            far[i] = (x[i] - x_te) >= remove_at
        if far.any():
            removed = pairwise_sum(g[far])
            keep = np.logical_not(far)
            x, z, g, kind, birth, vx, vz = x[keep], z[keep], g[keep], kind[keep], birth[keep], vx[keep], vz[keep]
            changed = True
    if merge_on and x.shape[0] > 1:
        xm, zm, gm, bm, vxm, vzm = x.copy(), z.copy(), g.copy(), birth.copy(), vx.copy(), vz.copy()
        keep = _merge_pass(xm, zm, gm, kind, bm, vxm, vzm, x_te, z_te, merge_start, merge_tol, chord)
        if not keep.all():
            x, z, g, kind, birth, vx, vz = xm[keep], zm[keep], gm[keep], kind[keep], bm[keep], vxm[keep], vzm[keep]
            changed = True
    return x, z, g, kind, birth, vx, vz, removed, changed


def thresholds(settings, chord: float, u_ref: float) -> dict:
    """The distances and the tolerance of ``settings`` (a :class:`~ldvm_cosim.config.WakeManagement`)
    in the solver's units, as :func:`fade` and :func:`manage` take them."""
    r = (settings.remove_beyond or 0.0) * chord
    return {"remove_on": settings.remove_beyond is not None, "outer": r * (1.0 + settings.fade),
            "width": r * settings.fade, "merge_on": settings.merge_beyond is not None,
            "merge_start": (settings.merge_beyond or 0.0) * chord,
            "merge_tol": settings.merge_tolerance * u_ref * math.sqrt(chord)}


def manage_wake(wake: Wake, x_te: float, z_te: float, settings, chord: float, u_ref: float) -> tuple[Wake, float]:
    """Apply removal and merging; returns the new wake (the same object if nothing changed) and
    the circulation removed from it."""
    t = thresholds(settings, chord, u_ref)
    *arrays, removed, changed = manage(wake.x, wake.z, wake.gamma, wake.kind, wake.birth, wake.vx, wake.vz,
                                       float(x_te), float(z_te), t["remove_on"], t["outer"], t["merge_on"],
                                       t["merge_start"], t["merge_tol"], float(chord))
    return (Wake(*arrays) if changed else wake), removed
