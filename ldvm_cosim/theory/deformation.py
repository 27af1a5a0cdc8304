"""Linear theory of a thin aerofoil whose camber line deforms arbitrarily and harmonically.

Theodorsen's general result (NACA Report 496 and its derivation for any chordwise distribution of
normal velocity): with the semichord b = c/2, ξ = (x − c/2)/b running from −1 at the leading edge to
+1 at the trailing edge, and w(ξ) the upward normal velocity of the camber line that the flow must
match (for a deformation η(x, t) positive up in a stream U in +x, w = ∂η/∂t + U ∂η/∂x in the linear
limit), the lift per span, positive up, is

    L = 2πρUb C(k) Q  −  2ρb² d/dt ∫₋₁¹ w √(1 − ξ²) dξ,      Q = −(1/π) ∫₋₁¹ w √((1 + ξ)/(1 − ξ)) dξ,

the circulatory part (lagged by Theodorsen's C(k), k = ωb/U) and the non-circulatory (apparent
mass) part. Checks written into the tests: a heave h (up) has w = ḣ, Q = −ḣ and L_nc = −πρb² ḧ; a
pitch α (nose up) about the mid-chord has w = −Uα − α̇ bξ, Q = Uα + …, L_nc = πρb²Uα̇.

For a mode η = c q(t) φ(x/c), q = Re[q0 e^{iωt}], the complex amplitude of the normal velocity is
w = q0 (iω c φ + U φ'), φ' = dφ/d(x/c). The integrals are taken in θ (ξ = −cos θ, θ = 0 at the LE),
where the weights become smooth: √((1 + ξ)/(1 − ξ)) dξ = (1 − cos θ) dθ and √(1 − ξ²) dξ = sin²θ dθ
(adaptive quadrature, split where the shape's slope jumps).

Conventions are the project's (:mod:`ldvm_cosim.theory.theodorsen`): c = 1, U = 1, ρ = 1 unless
given; Cl = L / (½ρU²c); complex amplitudes of e^{iωt}; k = ωc/(2U).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Callable

import numpy as np
from scipy.integrate import quad

from .theodorsen import theodorsen_function

__all__ = ["DeformationLift", "deformation_lift", "mode_lift"]


@dataclass(frozen=True)
class DeformationLift:
    """Complex amplitudes of the lift coefficient of a harmonic deformation: ``cl`` the total,
    ``cl_circulatory`` and ``cl_apparent`` its parts; ``q_three_quarter`` Theodorsen's Q [speed]
    (the downwash his circulatory lift sees); ``k`` the reduced frequency."""

    k: float
    cl: complex
    cl_circulatory: complex
    cl_apparent: complex
    q_three_quarter: complex


def _theta_integral(f: Callable[[float], complex], weight: Callable[[float], float], breaks_theta) -> complex:
    """∫₀^π f(θ) weight(θ) dθ for complex f, split at ``breaks_theta``."""
    edges = [0.0, *sorted(b for b in breaks_theta if 0.0 < b < math.pi), math.pi]
    re = im = 0.0
    for a, b in zip(edges[:-1], edges[1:]):
        re += quad(lambda t: (f(t) * weight(t)).real, a, b, epsabs=1e-13, epsrel=1e-11, limit=200)[0]
        im += quad(lambda t: (f(t) * weight(t)).imag, a, b, epsabs=1e-13, epsrel=1e-11, limit=200)[0]
    return complex(re, im)


def deformation_lift(k: float, w: Callable[[float], complex], breaks=(), chord: float = 1.0, u_ref: float = 1.0,
                     rho: float = 1.0) -> DeformationLift:
    """Lift of a harmonic normal-velocity distribution (module docstring).

    Parameters
    ----------
    k : float
        Reduced frequency ωc/(2U), > 0.
    w : callable
        ``w(xc)`` → complex amplitude of the upward normal velocity [length/time] the flow must
        match at chord fraction ``xc`` (a scalar).
    breaks : sequence of float
        Chord fractions where ``w`` jumps or kinks (the quadrature is split there).
    chord, u_ref, rho : float
        Chord, stream speed and density.

    Returns
    -------
    DeformationLift
        Complex amplitudes of Cl = L / (½ρU²c) and its parts.
    """
    if not (k > 0.0 and math.isfinite(k)):
        raise ValueError(f"deformation_lift: k = {k!r}: must be finite and > 0")
    b = 0.5 * chord
    omega = k * u_ref / b
    cth = [math.acos(1.0 - 2.0 * x) for x in breaks]  # xc = (1 − cos θ)/2

    def w_theta(t):
        return complex(w(0.5 * (1.0 - math.cos(t))))

    q = -_theta_integral(w_theta, lambda t: 1.0 - math.cos(t), cth) / math.pi
    i2 = _theta_integral(w_theta, lambda t: math.sin(t) ** 2, cth)
    lift_c = 2.0 * math.pi * rho * u_ref * b * complex(theodorsen_function(k)) * q
    lift_nc = -2.0 * rho * b * b * (1j * omega) * i2
    scale = 0.5 * rho * u_ref**2 * chord
    return DeformationLift(k=float(k), cl=(lift_c + lift_nc) / scale, cl_circulatory=lift_c / scale,
                           cl_apparent=lift_nc / scale, q_three_quarter=q)


def mode_lift(k: float, phi: Callable, dphi: Callable, q0: complex = 1.0, breaks=(), chord: float = 1.0,
              u_ref: float = 1.0, rho: float = 1.0) -> DeformationLift:
    """Lift of the mode η = c Re[q0 e^{iωt}] φ(x/c): w = q0 (iω c φ + U φ').

    Parameters
    ----------
    k : float
        Reduced frequency ωc/(2U).
    phi, dphi : callable
        φ(x/c) and its derivative dφ/d(x/c) (scalars or arrays in, the same out), e.g. the
        ``values`` and ``slopes`` of a :class:`~ldvm_cosim.aero.modes.ModeShape`.
    q0 : complex
        Complex amplitude of the modal coordinate.
    breaks : sequence of float
        Chord fractions where φ' jumps.
    chord, u_ref, rho : float
        As in :func:`deformation_lift`.

    Returns
    -------
    DeformationLift
    """
    omega = 2.0 * k * u_ref / chord

    def w(xc):
        x = np.array([xc], dtype=float)
        return q0 * (1j * omega * chord * complex(np.asarray(phi(x)).ravel()[0])
                     + u_ref * complex(np.asarray(dphi(x)).ravel()[0]))

    return deformation_lift(k, w, breaks=breaks, chord=chord, u_ref=u_ref, rho=rho)
