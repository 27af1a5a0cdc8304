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
    """Mean CT, CP (= heave + pitch parts), η, and the 2016 study's power and efficiency.

    Attributes
    ----------
    ct : float
        Mean thrust coefficient (over ½ρU²c).
    cp : float
        Mean input power coefficient CP = CP_heave + CP_pitch (over ½ρU³c).
    cp_heave, cp_pitch : float
        The heave and pitch parts of CP; the pitch part is −Cm α̇ (nose-up-positive moment).
    theta0 : float
        Pitch amplitude [rad].
    k : float
        Reduced frequency k = ωc/2U.
    """

    ct: float
    cp: float
    cp_heave: float
    cp_pitch: float
    theta0: float
    k: float

    @property
    def eta(self) -> float:
        """Efficiency η = CT/CP (NaN when CP = 0)."""
        return self.ct / self.cp if self.cp != 0 else math.nan

    @property
    def cp_2016(self) -> float:
        """The 2016 flap study's power, CP_heave − CP_pitch (pitch term's sign reversed, +Cm α̇)."""
        return self.cp_heave - self.cp_pitch

    @property
    def eta_2016(self) -> float:
        """The 2016 study's efficiency CT/cp_2016 (NaN when cp_2016 = 0)."""
        return self.ct / self.cp_2016 if self.cp_2016 != 0 else math.nan


def heave_pitch_linear(k: float, h0: float, theta0: float, psi: float, pivot: float = 1.0 / 3.0) -> LinearPropulsion:
    """Linear theory of a heaving and pitching plate at reduced frequency k.

    The motion is h = h0 sin ωt, θ = θ0 sin(ωt + ψ) about ``pivot``. CT is
    :func:`ldvm_cosim.theory.garrick.mean_thrust`; CP_heave = −½ Re[Cl · conj(2ik ĥ)] and
    CP_pitch = −½ Re[Cm · conj(2ik θ̂)] from Theodorsen's loads.

    Parameters
    ----------
    k : float
        Reduced frequency k = ωc/2U.
    h0 : float
        Heave amplitude [chords].
    theta0 : float
        Pitch amplitude [rad].
    psi : float
        Phase ψ by which the pitch leads the heave [rad].
    pivot : float, optional
        Pitch axis x_p [chords from the leading edge].

    Returns
    -------
    LinearPropulsion
        CT, CP and its parts.
    """
    phase_h, phase_a = -math.pi / 2, psi - math.pi / 2
    ct = mean_thrust(k, theta0, h0, phase_a, phase_h, pivot=pivot)
    loads = harmonic_loads(k, theta0, h0, 0.0, phase_a, phase_h, 0.0, pivot=pivot)
    rate = 2j * k
    cp_heave = float(-0.5 * np.real(loads.cl * np.conj(rate * loads.h)))
    cp_pitch = float(-0.5 * np.real(loads.cm_pivot * np.conj(rate * loads.alpha)))
    return LinearPropulsion(ct, cp_heave + cp_pitch, cp_heave, cp_pitch, theta0, k)


def anderson_linear(h0: float, alpha0_deg: float, psi_deg: float, strouhal: float, reading: str = "max_aoa",
                    pivot: float = 1.0 / 3.0, strouhal_basis: str = "heave") -> LinearPropulsion:
    """Linear theory of an Anderson case.

    Parameters
    ----------
    h0 : float
        Heave amplitude [chords].
    alpha0_deg : float
        The case's α0 [deg], read as ``reading`` (see :func:`ldvm_cosim.motion.anderson`).
    psi_deg : float
        Phase of the pitch ahead of the heave [deg].
    strouhal : float
        Strouhal number St = f A / U, A as ``strouhal_basis``.
    reading : str, optional
        How α0 is read (see :func:`ldvm_cosim.motion.anderson`). The default is the first-harmonic
        reading the study's stored tables were made with, not :func:`~ldvm_cosim.motion.anderson`'s.
    pivot : float, optional
        Pitch axis [chords from the leading edge] (also the pivot of the trailing-edge basis).
    strouhal_basis : str, optional
        ``"heave"`` (A = 2 h0, the default of the stored tables) or ``"trailing_edge"`` (see
        :func:`ldvm_cosim.motion.anderson`).

    Returns
    -------
    LinearPropulsion
        The result of :func:`heave_pitch_linear` for the case's kinematics.
    """
    kin = anderson(h0, math.radians(alpha0_deg), math.radians(psi_deg), strouhal, reading=reading,
                   strouhal_basis=strouhal_basis, pivot=pivot)
    return heave_pitch_linear(kin.omega / 2.0, kin.h0, kin.theta0, kin.psi, pivot)


def energy_check(k_values, h0: float = 0.5, theta_deg=(0, 10, 20, 30, 40), psi_deg=(0, 45, 90, 135),
                 pivot: float = 1.0 / 3.0) -> dict:
    """min of (CP − CT)/CP over a grid of motions for the project's power and for the 2016 sign.

    A negative value means a motion that makes more thrust power than it is given: impossible. The
    margin CP − CT is taken over the size of the power (the larger of |CP_heave|, |CP_pitch|, so that a
    CP ≈ 0 does not blow it up).

    Parameters
    ----------
    k_values : iterable of float
        Reduced frequencies k = ωc/2U.
    h0 : float, optional
        Heave amplitude [chords].
    theta_deg, psi_deg : sequence of float, optional
        Pitch amplitudes and phases [deg].
    pivot : float, optional
        Pitch axis [chords from the leading edge].

    Returns
    -------
    dict
        ``min_margin``: {"project": float, "2016": float}, the smallest margin of each power;
        ``at``: for each, (k, θ0 [deg], ψ [deg], CT, CP) of the motion where it is reached.
    """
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
