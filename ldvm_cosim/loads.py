"""Aerodynamic loads from the Fourier solution: the pressure integral, and the flat-plate closed forms.

Pressure jump across the camber line (lower minus upper), SPEC §3, with one addition:

    Δp(x) = ρ [ √(1 + η_x²) V_t(x) γ(x) + ∂Φ/∂t ],    Φ(x) = ∫_0^x γ dx' + Γ_LE,

with V_t = U cos α + ḣ sin α − α̇ η + u_t the tangential speed of the flow relative to the camber
line (u_t: the free vortices' chordwise velocity) and Φ the jump of the velocity potential across
the sheet. **Γ_LE** is the circulation that has left the plate through the leading edge (the sum of
all LEVs ever shed). Its cut runs from each LEV along its feeding sheet into the leading edge and
then along the plate: the potential jump just aft of the leading edge is Γ_LE, not zero, so that an
LEV shed in one step moves circulation from the plate to the flow without a pressure impulse on the
plate (the same reason the wake's circulation carries no pressure jump across the trailing-edge
wake: the Kutta condition). Without it, each LEV of strength Γ_l adds ρΓ_l/dt over the whole chord.
Check: at the trailing edge Φ(c) = Γ_LE + Γ_b = −Σ Γ_TEV, the potential jump of the TE wake alone.
``lev_pressure_correction=False`` (classic) leaves Γ_LE out.

Forces (per span), with the upward normal n and the chord direction t of the body axes:
normal force N = ∫ Δp dx; chordwise pressure force towards the LE X_p = ∫ Δp η_x dx (non-zero on a
deflected flap); leading-edge suction F_s = πρcU²A_0² (Cs = 2πA_0², Ramesh et al. 2014).
Cl = Cn cos α + (Cs + Cx_p) sin α, Cd = Cn sin α − (Cs + Cx_p) cos α;
Cm = ∫ Δp (x_p − x) dx / (½ρU²c²) (nose-up), Ch = ∫_{x_b}^c Δp (x_b − x) dx / (½ρU²c²) (+β sense).

Closed forms for the rigid flat plate (Ramesh et al. 2014; SPEC §3), with the A_1-rate coefficient of
the moment configurable (11/64 from the pressure integral; the classic codes print 3/16); the
Γ_LE correction adds 2Γ̇_LE/U² to Cn and −Γ̇_LE/U² to the moment about the leading edge.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

__all__ = ["LoadCoefficients", "pressure_loads", "closed_form_loads"]


@dataclass(frozen=True)
class LoadCoefficients:
    cn: float
    cs: float
    cx_pressure: float
    cl: float
    cd: float
    cm: float
    ch: float


def _resolve(cn, cs, cxp, cm, ch, alpha) -> LoadCoefficients:
    ca, sa = math.cos(alpha), math.sin(alpha)
    cx = cs + cxp
    cn, cx, cxp, cs, cm, ch = (float(v) for v in (cn, cx, cxp, cs, cm, ch))
    return LoadCoefficients(cn, cs, cxp, cn * ca + cx * sa, cn * sa - cx * ca, cm, ch)


def pressure_loads(grid, a, a_dot, gamma_le_dot, v_t_q, eta_x_q, weight_q, alpha, chord, u_ref, pivot) -> LoadCoefficients:
    """Loads by integrating Δp on the quadrature grid.

    ``a``, ``a_dot``: A_n and dA_n/dt; ``gamma_le_dot``: dΓ_LE/dt [length²/time²]; ``v_t_q``: V_t at
    the quadrature points [length/time]; ``eta_x_q``: camber slope there; ``weight_q``: the hinge-moment
    weight (x_b − x)/c there; ``pivot``: x_p/c.
    """
    c, u = chord, u_ref
    gamma_sin = 2.0 * u * (grid.gamma_sin @ a)                 # γ sin θ
    phi_dot = c * u * (grid.circ @ a_dot) + gamma_le_dot       # ∂Φ/∂t
    dp_sin = np.sqrt(1.0 + eta_x_q * eta_x_q) * v_t_q * gamma_sin + phi_dot * grid.sin_q  # (Δp/ρ) sin θ
    wdp = grid.weight_q * dp_sin * (0.5 * c)                   # (Δp/ρ) dx at each point
    q = 0.5 * u * u                                            # per unit density
    cn = wdp.sum() / (q * c)
    cxp = (wdp * eta_x_q).sum() / (q * c)
    cm = (wdp * (pivot - grid.xc_q)).sum() / (q * c)
    ch = (wdp * weight_q).sum() / (q * c)
    cs = 2.0 * math.pi * a[0] * a[0]
    return _resolve(cn, cs, cxp, cm, ch, alpha)


def closed_form_loads(grid, a, a_dot, gamma_le_dot, v_n, u_t_q, alpha, chord, u_ref, pivot, cm_a1_coeff) -> LoadCoefficients:
    """Rigid flat plate closed forms. ``v_n`` = U cos α + ḣ sin α; ``u_t_q``: free-vortex chordwise
    velocity at the quadrature points."""
    c, u = chord, u_ref
    tp = 2.0 * math.pi
    gamma_sin = 2.0 * u * (grid.gamma_sin @ a)
    wg = grid.weight_q * u_t_q * gamma_sin * (0.5 * c)         # u_t γ dx
    int_ut_gamma = wg.sum()
    int_x_ut_gamma = (wg * grid.xc_q).sum() * c
    cn = (tp * v_n / u * (a[0] + 0.5 * a[1])
          + tp * c / u * (0.75 * a_dot[0] + 0.25 * a_dot[1] + 0.125 * a_dot[2])
          + 2.0 / (u * u * c) * int_ut_gamma
          + 2.0 * gamma_le_dot / (u * u))
    cm_le = (-tp * (v_n / u * (0.25 * a[0] + 0.25 * a[1] - 0.125 * a[2])
                    + c / u * (7.0 / 16.0 * a_dot[0] + cm_a1_coeff * a_dot[1] + a_dot[2] / 16.0 - a_dot[3] / 64.0))
             - 2.0 / (u * u * c * c) * int_x_ut_gamma
             - gamma_le_dot / (u * u))
    cm = cn * pivot + cm_le
    cs = tp * a[0] * a[0]
    return _resolve(cn, cs, 0.0, cm, 0.0, alpha)
