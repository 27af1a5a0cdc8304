"""Relaxation of the fixed-point iterations of the implicit master.

The iteration is on the interface loads, Q_{k+1} = Q_k + ω_k r_k with r_k = Q̃(Q_k) − Q_k the
residual (Q̃: the aerofoil's answer to the motion that Q_k produces), all non-dimensional (the
coefficients Cl, Cm, Ch).
"""

from __future__ import annotations

import math

import numpy as np

__all__ = ["ConstantRelaxation", "AitkenRelaxation", "relaxation_from_spec"]


class ConstantRelaxation:
    """ω_k = ``omega`` in every iteration (1: plain fixed point).

    Parameters
    ----------
    omega : float, optional
        ω, in (0, 2].

    Raises
    ------
    ValueError
        If ``omega`` is outside (0, 2].
    """

    def __init__(self, omega: float = 0.5):
        if not (math.isfinite(omega) and 0 < omega <= 2):
            raise ValueError(f"relaxation omega = {omega!r}: must lie in (0, 2]")
        self.omega = float(omega)

    def start_step(self) -> None:
        """Nothing to do at the start of a step."""
        pass

    def factor(self, residual: np.ndarray) -> float:
        """ω, whatever the residual."""
        return self.omega


class AitkenRelaxation:
    """Aitken's dynamic relaxation (Irons & Tuck form, as used by Küttler & Wall 2008).

        ω_k = −ω_{k−1} r_{k−1}·(r_k − r_{k−1}) / |r_k − r_{k−1}|²,

    with ω_0 = ``omega0`` in the first iteration of every step, or, when ``reuse``, the magnitude of
    the previous step's last ω; |ω| is capped at ``omega_max``.

    Parameters
    ----------
    omega0 : float, optional
        ω_0, in (0, 2].
    omega_max : float, optional
        The cap on |ω|, ≥ ``omega0``.
    reuse : bool, optional
        Start each step from the previous step's last |ω| (at least 1e-3).

    Raises
    ------
    ValueError
        On an ``omega0`` outside (0, 2] or an ``omega_max`` below it.

    References
    ----------
    U. Küttler and W. A. Wall, "Fixed-point fluid–structure interaction solvers with dynamic
    relaxation", Comput. Mech. 43 (2008) 61–72.
    """

    def __init__(self, omega0: float = 0.5, omega_max: float = 2.0, reuse: bool = False):
        if not (math.isfinite(omega0) and 0 < omega0 <= 2):
            raise ValueError(f"aitken omega0 = {omega0!r}: must lie in (0, 2]")
        if not (math.isfinite(omega_max) and omega_max >= omega0):
            raise ValueError(f"aitken omega_max = {omega_max!r}: must be >= omega0")
        self.omega0, self.omega_max, self.reuse = float(omega0), float(omega_max), bool(reuse)
        self._omega = self.omega0
        self._r_prev = None

    def start_step(self) -> None:
        """Reset ω for a new step (ω_0, or the previous step's last |ω| with ``reuse``)."""
        if self.reuse and self._r_prev is not None:
            self._omega = min(max(abs(self._omega), 1e-3), self.omega_max)
        else:
            self._omega = self.omega0
        self._r_prev = None

    def factor(self, residual: np.ndarray) -> float:
        """ω_k for the residual r_k (the formula of the class docstring).

        Parameters
        ----------
        residual : ndarray
            r_k, non-dimensional.

        Returns
        -------
        float
            ω_k (unchanged when the update is not finite or zero).
        """
        r = np.asarray(residual, dtype=float)
        if self._r_prev is not None:
            dr = r - self._r_prev
            denom = float(dr @ dr)
            if denom > 0.0:
                w = -self._omega * float(self._r_prev @ dr) / denom
                if math.isfinite(w) and w != 0.0:
                    self._omega = math.copysign(min(abs(w), self.omega_max), w)
        self._r_prev = r.copy()
        return self._omega


def relaxation_from_spec(spec) -> ConstantRelaxation | AitkenRelaxation:
    """"aitken", a number (constant ω), or a relaxation object.

    Parameters
    ----------
    spec : str or float or ConstantRelaxation or AitkenRelaxation
        "aitken" (Aitken with ``reuse``), "none" (ω = 1), a number, or an object (returned as is).

    Returns
    -------
    ConstantRelaxation or AitkenRelaxation
        The relaxation.

    Raises
    ------
    ValueError
        On anything else.
    """
    if isinstance(spec, (ConstantRelaxation, AitkenRelaxation)):
        return spec
    if isinstance(spec, str):
        if spec == "aitken":
            return AitkenRelaxation(reuse=True)
        if spec == "none":
            return ConstantRelaxation(1.0)
        raise ValueError(f"relaxation = {spec!r}: give 'aitken', 'none', a number or a relaxation object")
    if isinstance(spec, (int, float)):
        return ConstantRelaxation(float(spec))
    raise ValueError(f"relaxation = {spec!r}: give 'aitken', 'none', a number or a relaxation object")
