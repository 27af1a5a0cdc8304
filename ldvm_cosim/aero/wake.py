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
    x: np.ndarray
    z: np.ndarray
    gamma: np.ndarray
    kind: np.ndarray
    birth: np.ndarray
    vx: np.ndarray
    vz: np.ndarray

    @classmethod
    def empty(cls) -> "Wake":
        f = np.empty(0)
        return cls(f, f, f, np.empty(0, dtype=np.int8), f, f, f)

    def __len__(self) -> int:
        return int(self.x.shape[0])

    @property
    def n_tev(self) -> int:
        return int(np.count_nonzero(self.kind == TEV))

    @property
    def n_lev(self) -> int:
        return int(np.count_nonzero(self.kind == LEV))

    def total_circulation(self) -> float:
        return float(np.sum(self.gamma))

    def arrays(self) -> dict:
        return {f: getattr(self, f) for f in _FIELDS}

    @classmethod
    def from_arrays(cls, d: dict) -> "Wake":
        return cls(*(np.ascontiguousarray(d[f], dtype=np.int8 if f == "kind" else float) for f in _FIELDS))
