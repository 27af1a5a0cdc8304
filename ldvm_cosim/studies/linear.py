"""Linear theory (Theodorsen–Garrick) of the Anderson kinematics, and the sign of the pitch power.

For h = h0 sin ωt, θ = θ0 sin(ωt + ψ) about the pivot x_p (c/3), k = ωc/2U = π St c/(2 h0):

* CT from :func:`ldvm_cosim.theory.garrick.mean_thrust` (leading-edge suction minus the tilt of the
  normal force), CP and its heave and pitch parts from Theodorsen's loads,
  CP_heave = −½ Re[Cl · conj(2ik ĥ)], CP_pitch = −½ Re[Cm · conj(2ik θ̂)] (docs/formulation.md §1: the input power
  under a nose-up-positive moment is −Cm α̇).
* ``cp_2016`` is the power with the pitch term's sign reversed, CP_heave − CP_pitch, as the 2016 flap
  study integrated it (+Cm α̇). Energy conservation decides between them: the power put in must cover
  the thrust power and the kinetic energy left in the wake, so CP ≥ CT (η ≤ 1) for every motion.
  :func:`energy_check` scans motions for violations.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..motion import anderson
from ..theory.garrick import mean_thrust
from ..theory.theodorsen import harmonic_loads

__all__ = ["LinearPropulsion", "anderson_linear", "heave_pitch_linear", "energy_check"]


@dataclass(frozen=True)
class LinearPropulsion:
    """Mean CT, CP (= heave + pitch parts), η, and the 2016 study's power and efficiency."""

    ct: float
    cp: float
    cp_heave: float
    cp_pitch: float
    theta0: float
    k: float

    @property
    def eta(self) -> float:
        return self.ct / self.cp if self.cp != 0 else math.nan

    @property
    def cp_2016(self) -> float:
        return self.cp_heave - self.cp_pitch

    @property
    def eta_2016(self) -> float:
        return self.ct / self.cp_2016 if self.cp_2016 != 0 else math.nan


def heave_pitch_linear(k: float, h0: float, theta0: float, psi: float, pivot: float = 1.0 / 3.0) -> LinearPropulsion:
    """Linear theory of h = h0 sin ωt [chords], θ = θ0 sin(ωt + ψ) [rad] at reduced frequency k."""
    phase_h, phase_a = -math.pi / 2, psi - math.pi / 2
    ct = mean_thrust(k, theta0, h0, phase_a, phase_h, pivot=pivot)
    loads = harmonic_loads(k, theta0, h0, 0.0, phase_a, phase_h, 0.0, pivot=pivot)
    rate = 2j * k
    cp_heave = float(-0.5 * np.real(loads.cl * np.conj(rate * loads.h)))
    cp_pitch = float(-0.5 * np.real(loads.cm_pivot * np.conj(rate * loads.alpha)))
    return LinearPropulsion(ct, cp_heave + cp_pitch, cp_heave, cp_pitch, theta0, k)


def anderson_linear(h0: float, alpha0_deg: float, psi_deg: float, strouhal: float, reading: str = "max_aoa",
                    pivot: float = 1.0 / 3.0) -> LinearPropulsion:
    """Linear theory of an Anderson case (α0 read as ``reading``, see :func:`ldvm_cosim.motion.anderson`)."""
    kin = anderson(h0, math.radians(alpha0_deg), math.radians(psi_deg), strouhal, reading=reading)
    return heave_pitch_linear(kin.omega / 2.0, kin.h0, kin.theta0, kin.psi, pivot)


def energy_check(k_values, h0: float = 0.5, theta_deg=(0, 10, 20, 30, 40), psi_deg=(0, 45, 90, 135),
                 pivot: float = 1.0 / 3.0) -> dict:
    """min of (CP − CT)/CP over a grid of motions for the project's power and for the 2016 sign.

    A negative value means a motion that makes more thrust power than it is given: impossible."""
    worst = {"project": math.inf, "2016": math.inf}
    where = {"project": None, "2016": None}
    for k in k_values:
        for th in theta_deg:
            for ps in psi_deg:
                r = heave_pitch_linear(k, h0, math.radians(th), math.radians(ps), pivot)
                for name, cp in (("project", r.cp), ("2016", r.cp_2016)):
                    # the margin CP − CT, over the size of the power (the heave part alone if CP ≈ 0)
                    margin = (cp - r.ct) / max(abs(r.cp_heave), abs(r.cp_pitch), 1e-12)
                    if margin < worst[name]:
                        worst[name] = margin
                        where[name] = (k, th, ps, r.ct, cp)
    return {"min_margin": worst, "at": where}
