"""The free vortices: a struct of arrays, immutable once built (every step makes a new one).

Positions are in the inertial frame fixed to the undisturbed fluid: x downstream, z up; the foil
moves in −x, so the wake stays roughly where it was shed. Circulation is clockwise positive (the
sign of the bound circulation of a lifting foil), so a starting vortex is negative.

Arrays: ``x, z`` [length], ``gamma`` [length²/time], ``kind`` (int8: ``TEV`` = 0, ``LEV`` = 1),
``birth`` [time] (the time the vortex was shed; age = t − birth), and ``vx, vz`` [length/time], the
velocity used in the last convection step (NaN before the first), which second-order Adams–Bashforth
convection needs.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["Wake", "TEV", "LEV"]

TEV = np.int8(0)
LEV = np.int8(1)

_FIELDS = ("x", "z", "gamma", "kind", "birth", "vx", "vz")


@dataclass(frozen=True)
class Wake:
    """The free vortices as a frozen struct of equal-length arrays, in shedding order.

    Parameters
    ----------
    x, z : ndarray of float64
        Positions [length] in the inertial frame: x downstream, z up.
    gamma : ndarray of float64
        Circulations Γ [length²/time], clockwise positive.
    kind : ndarray of int8
        ``TEV`` (0) or ``LEV`` (1).
    birth : ndarray of float64
        The time each vortex was shed [time]; its age is t − birth.
    vx, vz : ndarray of float64
        The velocity used in the last convection step [length/time] (NaN before the first), for the
        second-order Adams–Bashforth convection.
    """
    x: np.ndarray
    z: np.ndarray
    gamma: np.ndarray
    kind: np.ndarray
    birth: np.ndarray
    vx: np.ndarray
    vz: np.ndarray

    @classmethod
    def empty(cls) -> "Wake":
        """A wake with no vortices."""
        f = np.empty(0)
        return cls(f, f, f, np.empty(0, dtype=np.int8), f, f, f)

    def __len__(self) -> int:
        """The number of free vortices."""
        return int(self.x.shape[0])

    @property
    def n_tev(self) -> int:
        """The number of trailing-edge vortices."""
        return int(np.count_nonzero(self.kind == TEV))

    @property
    def n_lev(self) -> int:
        """The number of leading-edge vortices."""
        return int(np.count_nonzero(self.kind == LEV))

    def total_circulation(self) -> float:
        """Σ Γ of the free vortices [length²/time], clockwise positive."""
        return float(np.sum(self.gamma))

    def arrays(self) -> dict:
        """The arrays by field name (the same objects, not copies)."""
        return {f: getattr(self, f) for f in _FIELDS}

    @classmethod
    def from_arrays(cls, d: dict) -> "Wake":
        """A wake from a dict of arrays keyed by field name (as :meth:`arrays` gives).

        Each array is made contiguous, float64 (int8 for ``kind``).
        """
        return cls(*(np.ascontiguousarray(d[f], dtype=np.int8 if f == "kind" else float) for f in _FIELDS))
