"""Extrapolation of the interface loads to the end of a step (what the structure steps with)."""

from __future__ import annotations

import numpy as np

__all__ = ["LoadPredictor"]

_ORDERS = {"last": 0, "linear": 1, "quadratic": 2}


class LoadPredictor:
    """Predict Q(t + dt) from the loads of the last steps (equal steps assumed).

    Falls back to a lower order until enough loads are known.

    Parameters
    ----------
    kind : str, optional
        "last" (Q_n, the classic staggered scheme), "linear" (2Q_n − Q_{n−1}) or "quadratic"
        (3Q_n − 3Q_{n−1} + Q_{n−2}).

    Raises
    ------
    ValueError
        On an unknown ``kind``.
    """

    def __init__(self, kind: str = "last"):
        if kind not in _ORDERS:
            raise ValueError(f"predictor = {kind!r}: must be one of {sorted(_ORDERS)}")
        self.kind = kind
        self.order = _ORDERS[kind]
        self._past: list[np.ndarray] = []

    def push(self, q: np.ndarray) -> None:
        """Record the loads of the step just completed."""
        self._past.append(np.array(q, dtype=float))
        del self._past[: -3]

    def predict(self, current: np.ndarray) -> np.ndarray:
        """Q at t + dt.

        Parameters
        ----------
        current : ndarray
            The force acting now (used until a step has been pushed).

        Returns
        -------
        ndarray
            The prediction.
        """
        p = self._past
        if not p:
            return np.array(current, dtype=float)
        order = min(self.order, len(p) - 1)
        if order == 0:
            return p[-1].copy()
        if order == 1:
            return 2.0 * p[-1] - p[-2]
        return 3.0 * p[-1] - 3.0 * p[-2] + p[-3]
