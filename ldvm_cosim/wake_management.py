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

from .wake import Wake

__all__ = ["manage_wake", "fade_weights"]


def fade_weights(wake: Wake, x_te: float, settings, chord: float):
    """w ∈ [0, 1] per vortex (None when removal is off): the fraction of its circulation that induces."""
    if settings.remove_beyond is None or not len(wake):
        return None
    r = settings.remove_beyond * chord
    s = np.clip((r * (1.0 + settings.fade) - (wake.x - x_te)) / (r * settings.fade), 0.0, 1.0)
    return s * s * (3.0 - 2.0 * s)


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


def manage_wake(wake: Wake, x_te: float, z_te: float, settings, chord: float, u_ref: float) -> tuple[Wake, float]:
    """Apply removal and merging; returns the new wake (the same object if nothing changed) and
    the circulation removed from it."""
    removed = 0.0
    if settings.remove_beyond is not None and len(wake):
        far = (wake.x - x_te) >= settings.remove_beyond * chord * (1.0 + settings.fade)
        if far.any():
            removed = float(np.sum(wake.gamma[far]))
            wake = wake.subset(~far)
    if settings.merge_beyond is not None and len(wake) > 1:
        x, z, g = wake.x.copy(), wake.z.copy(), wake.gamma.copy()
        birth, vx, vz = wake.birth.copy(), wake.vx.copy(), wake.vz.copy()
        keep = _merge_pass(x, z, g, wake.kind, birth, vx, vz, x_te, z_te, settings.merge_beyond * chord,
                           settings.merge_tolerance * u_ref * math.sqrt(chord), chord)
        if not keep.all():
            wake = Wake(x[keep], z[keep], g[keep], wake.kind[keep], birth[keep], vx[keep], vz[keep])
    return wake, removed
