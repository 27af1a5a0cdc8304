"""Post-processing of time histories: first harmonics and cycle-averaged propulsion.

Conventions (docs/formulation.md §1): thrust CT = −mean(Cd); input power by the actuators
CP = −mean(Cl ḣ/U + Cm α̇ c/U + Ch β̇ c/U) (heave, pitch and flap parts reported separately);
propulsive efficiency η = CT / CP.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

__all__ = ["first_harmonic", "CycleAnalysis", "cycle_analysis", "power_coefficients"]


def first_harmonic(t: np.ndarray, y: np.ndarray, omega: float, t_from: float | None = None,
                   t_to: float | None = None) -> tuple[complex, float]:
    """Complex amplitude Y and mean of y(t) ≈ mean + Re[Y e^{iωt}] by least squares over [t_from, t_to]
    (default: the last whole period of the record). Works for any sampling, not only whole cycles."""
    t = np.asarray(t, dtype=float)
    y = np.asarray(y, dtype=float)
    period = 2.0 * math.pi / omega
    t_to = t[-1] if t_to is None else t_to
    t_from = t_to - period if t_from is None else t_from
    m = (t > t_from - 1e-12 * period) & (t <= t_to + 1e-12 * period)
    if m.sum() < 4:
        raise ValueError("first_harmonic: fewer than 4 samples in the window")
    x = np.column_stack([np.ones(m.sum()), np.cos(omega * t[m]), np.sin(omega * t[m])])
    c = np.linalg.lstsq(x, y[m], rcond=None)[0]
    return complex(c[1], -c[2]), float(c[0])


def power_coefficients(hist, chord: float = 1.0, u_ref: float = 1.0) -> dict[str, np.ndarray]:
    """Instantaneous input power coefficients: heave −Cl ḣ/U, pitch −Cm α̇ c/U, flap −Ch β̇ c/U."""
    heave = -np.asarray(hist["cl"]) * np.asarray(hist["h_dot"]) / u_ref
    pitch = -np.asarray(hist["cm"]) * np.asarray(hist["alpha_dot"]) * chord / u_ref
    flap = -np.asarray(hist["ch"]) * np.asarray(hist["beta_dot"]) * chord / u_ref
    return {"heave": heave, "pitch": pitch, "flap": flap, "total": heave + pitch + flap}


@dataclass(frozen=True)
class CycleAnalysis:
    """Cycle-averaged thrust, power and efficiency over whole cycles, with a periodicity check.

    ``ct``, ``cp``, ``eta`` over the chosen cycles; ``cp_heave``, ``cp_pitch``, ``cp_flap`` the split
    of the power; ``per_cycle`` a dict of arrays (ct, cp) per cycle; ``cycle_change`` the relative
    change of CT and CP between the last two analysed cycles (a periodic state gives small values).
    """

    ct: float
    cp: float
    eta: float
    cp_heave: float
    cp_pitch: float
    cp_flap: float
    cycles: tuple[int, int]
    per_cycle: dict
    cycle_change: dict

    def as_dict(self) -> dict:
        return {"ct": self.ct, "cp": self.cp, "eta": self.eta, "cp_heave": self.cp_heave,
                "cp_pitch": self.cp_pitch, "cp_flap": self.cp_flap, "cycles": list(self.cycles),
                "cycle_change": self.cycle_change}


def _cycle_mean(t, y, t0, t1):
    """Time average of samples y(t) (each the value at the end of its step) over (t0, t1]."""
    m = (t > t0 + 1e-9 * (t1 - t0)) & (t <= t1 + 1e-9 * (t1 - t0))
    if not m.any():
        raise ValueError(f"cycle analysis: no samples in ({t0}, {t1}]")
    return float(np.mean(y[m]))


def cycle_analysis(hist, period: float, cycles: tuple[int, int] | None = None, chord: float = 1.0,
                   u_ref: float = 1.0, t_start: float = 0.0) -> CycleAnalysis:
    """Mean CT, CP and η over whole cycles ``cycles = (first, last)`` (1-based, inclusive; default:
    all complete cycles after the first). ``hist`` needs t, cd, cl, cm, ch and the input rates."""
    t = np.asarray(hist["t"], dtype=float)
    half_step = 0.5 * (t[-1] - t[-2]) if t.size > 1 else 0.0  # a cycle that ends within half a step counts
    n_complete = int(math.floor((t[-1] - t_start + half_step) / period))
    if n_complete < 1:
        raise ValueError(f"cycle analysis: the record ({t[-1] - t_start:.4g}) is shorter than one period ({period:.4g})")
    if cycles is None:
        cycles = (2, n_complete) if n_complete >= 2 else (1, 1)
    first, last = cycles
    if not (1 <= first <= last <= n_complete):
        raise ValueError(f"cycle analysis: cycles = {cycles}: must satisfy 1 <= first <= last <= {n_complete}")
    p = power_coefficients(hist, chord, u_ref)
    thrust = -np.asarray(hist["cd"], dtype=float)
    ct_c, cp_c = [], []
    for k in range(first, last + 1):
        a, b = t_start + (k - 1) * period, t_start + k * period
        ct_c.append(_cycle_mean(t, thrust, a, b))
        cp_c.append(_cycle_mean(t, p["total"], a, b))
    a, b = t_start + (first - 1) * period, t_start + last * period
    ct = _cycle_mean(t, thrust, a, b)
    parts = {k: _cycle_mean(t, p[k], a, b) for k in ("heave", "pitch", "flap", "total")}
    cp = parts["total"]
    change = {"ct": math.nan, "cp": math.nan}
    if len(ct_c) >= 2:
        change = {"ct": abs(ct_c[-1] - ct_c[-2]) / max(abs(ct_c[-1]), 1e-12),
                  "cp": abs(cp_c[-1] - cp_c[-2]) / max(abs(cp_c[-1]), 1e-12)}
    return CycleAnalysis(ct, cp, ct / cp if cp != 0 else math.nan, parts["heave"], parts["pitch"], parts["flap"],
                         (first, last), {"ct": np.array(ct_c), "cp": np.array(cp_c)}, change)
