"""No free vortex passes through the aerofoil: a vortex that crossed the camber line is mirrored back.

A discrete vortex has no thickness and the plate is an infinitely thin sheet, so nothing in the
convection stops a free vortex from passing through the aerofoil between two steps, either carried
by the flow or swept over by the moving plate. Once on the wrong side it sits inside the bound
sheet's jump in tangential velocity and is flung about; in heavy LEV shedding this fed back into
the Kelvin/LESP solve and blew runs up (loads of 10³–10⁵, see issue 7). Inviscid flow cannot cross
a solid wall, so after each step every vortex that was over the aerofoil (its chordwise body
coordinate between the leading and the trailing edge) and ended over it on the other side of the
camber line is put back at its mirror image about the camber line: the same chordwise station and
the same distance from the camber line, on the side it came from.

Mirroring keeps the circulation (Kelvin's theorem is untouched) and, for a flat plate, the vortex's
normal velocity on the plate — which is all that the Fourier coefficients see of it — so the
loads do not jump. Body coordinates (SPEC §2): x_rel along the chord from the pivot (downstream
positive), n along the normal (up positive at α = 0); inertial X = x_p + x_rel cos α + n sin α,
Z = h − x_rel sin α + n cos α.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

__all__ = ["PlatePose", "keep_sides"]


@dataclass(frozen=True)
class PlatePose:
    """Where the camber line is at one instant.

    ``x_rel`` [length]: the chord nodes' body x from the pivot, increasing from the LE to the TE;
    ``eta`` [length]: the camber line's normal offset at those nodes (flap included); ``alpha`` [rad]
    nose-up; ``x_pivot``, ``h`` [length]: the pivot's inertial position.
    """

    x_rel: np.ndarray
    eta: np.ndarray
    alpha: float
    x_pivot: float
    h: float

    def offset(self, x: np.ndarray, z: np.ndarray):
        """For inertial points: whether each lies over the aerofoil (strictly between LE and TE),
        its body x and its signed normal distance from the camber line (positive on the upper side)."""
        ca, sa = math.cos(self.alpha), math.sin(self.alpha)
        dx, dz = x - self.x_pivot, z - self.h
        xr = dx * ca - dz * sa
        n = dx * sa + dz * ca
        over = (xr > self.x_rel[0]) & (xr < self.x_rel[-1])
        return over, xr, n - np.interp(xr, self.x_rel, self.eta)

    def to_inertial(self, xr: np.ndarray, d: np.ndarray):
        """Inertial position of the body point at chord station ``xr``, distance ``d`` off the camber line."""
        n = np.interp(xr, self.x_rel, self.eta) + d
        ca, sa = math.cos(self.alpha), math.sin(self.alpha)
        return self.x_pivot + xr * ca + n * sa, self.h - xr * sa + n * ca


def keep_sides(x0, z0, before: PlatePose, x1, z1, after: PlatePose):
    """Positions (x1, z1) with every vortex that crossed the aerofoil mirrored back.

    (x0, z0) are the vortices' positions when the aerofoil was at ``before``, (x1, z1) their positions
    now, with the aerofoil at ``after``. A vortex crossed when it is over the aerofoil at both instants
    with the camber-line distance of opposite signs. Returns (x, z, n_crossed); the input arrays are not
    modified (new arrays are returned when anything moved).
    """
    over0, _, d0 = before.offset(x0, z0)
    over1, xr1, d1 = after.offset(x1, z1)
    crossed = over0 & over1 & ((d0 > 0.0) != (d1 > 0.0))
    n = int(np.count_nonzero(crossed))
    if n == 0:
        return x1, z1, 0
    x, z = x1.copy(), z1.copy()
    x[crossed], z[crossed] = after.to_inertial(xr1[crossed], -d1[crossed])
    return x, z, n
