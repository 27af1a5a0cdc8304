"""The two records that cross the step interface: the body's kinematic state and the loads.

Sign conventions (docs/formulation.md §1), in the units of the solver's configuration (non-dimensional by default:
chord c = 1, reference speed U = 1, time in c/U):

* ``alpha`` pitch [rad], positive nose-up; ``alpha_dot`` its rate [rad / time unit].
* ``h`` heave of the pivot [length], positive **up**; ``h_dot`` its rate [length / time unit].
* ``beta`` flap deflection about the hinge [rad], positive trailing-edge **down**; ``beta_dot``.
* ``u`` forward speed of the foil [length / time unit]; ``None`` means the configured ``u_ref``.
  The foil moves in −x; the flow comes from the left.

Loads are coefficients over ½ρU²c (forces) and ½ρU²c² (moments), with U = ``u_ref``:

* ``cl`` lift ⟂ freestream, positive up; ``cd`` drag, positive downstream (thrust = −cd);
* ``cn`` normal force (body axes, positive along the upward normal); ``cs`` leading-edge suction;
* ``cm`` pitching moment about the pivot, positive nose-up;
* ``ch`` hinge moment about the hinge, positive in the +β sense (trailing edge down);
* ``lesp`` the leading-edge suction parameter A0; ``gamma_bound`` the bound circulation
  (clockwise positive, so positive with positive lift) [length²/time];
* ``lift``, ``drag`` [force/span, N/m when the inputs are SI], ``moment``, ``hinge_moment`` [N·m/m].
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass, fields

__all__ = ["BodyState", "Loads"]


@dataclass(frozen=True)
class BodyState:
    """Kinematic state of the rigid body and its flap at one instant (see module docstring)."""

    alpha: float = 0.0
    alpha_dot: float = 0.0
    h: float = 0.0
    h_dot: float = 0.0
    beta: float = 0.0
    beta_dot: float = 0.0
    u: float | None = None

    def as_dict(self) -> dict:
        return asdict(self)

    def replace(self, **changes) -> "BodyState":
        values = self.as_dict()
        values.update(changes)
        return BodyState(**values)

    def validate(self, alpha_limit: float, beta_limit: float) -> None:
        """Raise ``ValueError`` naming the field and value if this state is not acceptable.

        Every field must be a finite real number; |alpha| <= alpha_limit and |beta| <= beta_limit
        [rad]; the forward speed, when given, must be positive.
        """
        for f in fields(self):
            value = getattr(self, f.name)
            if value is None and f.name == "u":
                continue
            try:
                x = float(value)
            except (TypeError, ValueError):
                raise ValueError(f"BodyState.{f.name} = {value!r}: not a real number") from None
            if not math.isfinite(x):
                raise ValueError(f"BodyState.{f.name} = {value!r}: must be finite")
        if abs(self.alpha) > alpha_limit:
            raise ValueError(
                f"BodyState.alpha = {self.alpha!r} rad ({math.degrees(self.alpha):.1f} deg): "
                f"beyond the limit |alpha| <= {alpha_limit:.4f} rad ({math.degrees(alpha_limit):.0f} deg)"
            )
        if abs(self.beta) > beta_limit:
            raise ValueError(
                f"BodyState.beta = {self.beta!r} rad ({math.degrees(self.beta):.1f} deg): "
                f"beyond the limit |beta| <= {beta_limit:.4f} rad ({math.degrees(beta_limit):.0f} deg)"
            )
        if self.u is not None and not float(self.u) > 0.0:
            raise ValueError(f"BodyState.u = {self.u!r}: the forward speed must be positive")


@dataclass(frozen=True)
class Loads:
    """Aerodynamic loads at the end of a step (see module docstring for units and signs)."""

    time: float
    step: int
    cl: float
    cd: float
    cm: float
    ch: float
    cn: float
    cs: float
    lesp: float
    gamma_bound: float
    n_tev: int
    n_lev: int
    lift: float
    drag: float
    moment: float
    hinge_moment: float
    gamma_tev: float = 0.0      # strength of the TEV shed in this step
    gamma_lev: float = 0.0      # strength of the LEV shed in this step (0 if none)
    lev_shed: bool = False      # True if an LEV was shed in this step

    def as_dict(self) -> dict:
        return asdict(self)

    @classmethod
    def field_names(cls) -> tuple[str, ...]:
        return tuple(f.name for f in fields(cls))
