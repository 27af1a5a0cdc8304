"""The two records that cross the step interface: the body's kinematic state and the loads.

Sign conventions (docs/formulation.md §1), in the units of the solver's configuration (non-dimensional by default:
chord c = 1, reference speed U = 1, time in c/U):

* ``alpha`` pitch [rad], positive nose-up; ``alpha_dot`` its rate [rad / time unit].
* ``h`` heave of the pivot [length], positive **up**; ``h_dot`` its rate [length / time unit].
* ``beta`` flap deflection about the hinge [rad], positive trailing-edge **down**; ``beta_dot``.
* ``u`` forward speed of the foil [length / time unit]; ``None`` means the configured ``u_ref``.
  The foil moves in −x; the flow comes from the left.
* ``q``, ``q_dot`` modal coordinates of a flexible camber line and their rates [dimensionless,
  1 / time unit]: η_def = c Σ q_j φ_j(x/c), positive up (``SolverConfig.modes``); empty tuples
  for a rigid camber line.

Loads are coefficients over ½ρU²c (forces) and ½ρU²c² (moments), with U = ``u_ref``:

* ``cl`` lift ⟂ freestream, positive up; ``cd`` drag, positive downstream (thrust = −cd);
* ``cn`` normal force (body axes, positive along the upward normal); ``cs`` leading-edge suction;
* ``cm`` pitching moment about the pivot, positive nose-up;
* ``ch`` hinge moment about the hinge, positive in the +β sense (trailing edge down);
* ``lesp`` the leading-edge suction parameter A0; ``gamma_bound`` the bound circulation
  (clockwise positive, so positive with positive lift) [length²/time];
* ``lift``, ``drag`` [force/span, N/m when the inputs are SI], ``moment``, ``hinge_moment`` [N·m/m];
* ``q_force`` the modal generalised-force coefficients C_Qj = ∫₀¹ ΔC_p φ_j d(x/c) (ΔC_p positive
  pushing the camber line up, so C_Qj does positive work when q_j grows), over ½ρU²c² like ``ch``
  (the force is Q_j = ½ρU²c² C_Qj, conjugate to q_j): a flap-shaped mode φ = min(0, x_b/c − x/c)
  gives ``ch``. Empty without modes.
"""

from __future__ import annotations

import math
import numbers
from dataclasses import asdict, dataclass, fields

__all__ = ["BodyState", "Loads", "real_number"]


def real_number(name: str, value) -> float:
    """``value`` as a plain Python float, or ``ValueError`` naming ``name`` and the value.

    Accepts Python and numpy real scalars (ints included) and 0-d real arrays; refuses strings,
    booleans, complex numbers, anything else, and integers too large for a float.

    Parameters
    ----------
    name : str
        The name the error message gives the value.
    value : object
        The value to convert.

    Returns
    -------
    float
        The value as a plain float. The result is a copy: changing the caller's object afterwards
        (a 0-d array, say) changes nothing here. Non-finite values are returned as they are
        (whether they are acceptable is the caller's call).

    Raises
    ------
    ValueError
        If ``value`` is not a real number, or is an integer too large for a float.
    """
    if type(value) is float:  # the common case, at once
        return value
    shape = getattr(value, "shape", None)
    if shape == () and hasattr(value, "dtype") and not isinstance(value, numbers.Number):
        value = value[()]  # a 0-d array: its scalar
    if isinstance(value, (bool, str, bytes)) or not isinstance(value, numbers.Real) or \
            type(value).__name__ in ("bool_", "bool"):
        raise ValueError(f"{name} = {value!r}: not a real number ({type(value).__name__})")
    try:
        return float(value)
    except OverflowError:
        text = repr(value)
        text = text if len(text) <= 24 else f"{text[:12]}…({len(text)} digits)"
        raise ValueError(f"{name} = {text}: too large for a float") from None
    except (TypeError, ValueError):
        raise ValueError(f"{name} = {value!r}: not a real number ({type(value).__name__})") from None


def _real_tuple(name: str, values) -> tuple:
    """``values`` (a sequence of real numbers, or one 1-D array) as a tuple of plain floats.

    Raises ``ValueError`` naming ``name[j]`` for an entry that is not a real number.
    """
    if isinstance(values, (str, bytes, dict)) or getattr(values, "ndim", 1) != 1:
        raise ValueError(f"{name} = {values!r}: must be a sequence of real numbers")
    try:
        items = list(values)
    except TypeError:
        raise ValueError(f"{name} = {values!r}: must be a sequence of real numbers") from None
    return tuple(real_number(f"{name}[{j}]", v) for j, v in enumerate(items))


#: The fields of :class:`BodyState` that are always a real number.
_REAL_FIELDS = ("alpha", "alpha_dot", "h", "h_dot", "beta", "beta_dot")


@dataclass(frozen=True)
class BodyState:
    """Kinematic state of the rigid body and its flap at one instant.

    Every field is converted to a plain float when the state is made (:func:`real_number`), and
    the state never refers to the caller's objects. Whether the values are acceptable to a solver
    (finite, within its limits) is :meth:`validate`'s business. Units and signs are those of the
    module docstring.

    Parameters
    ----------
    alpha : float, optional
        Pitch [rad], positive nose-up.
    alpha_dot : float, optional
        Its rate [rad / time unit].
    h : float, optional
        Heave of the pivot [length], positive up.
    h_dot : float, optional
        Its rate [length / time unit].
    beta : float, optional
        Flap deflection about the hinge [rad], positive trailing-edge down.
    beta_dot : float, optional
        Its rate [rad / time unit].
    u : float or None, optional
        Forward speed of the foil [length / time unit] (the foil moves in −x); None means the
        configured ``u_ref``.
    q, q_dot : sequence of float, optional
        Modal coordinates of a flexible camber line [dimensionless] and their rates
        [1 / time unit]; empty for a rigid camber line.

    Raises
    ------
    ValueError
        If a field is a string, a boolean or a number too large for a float (naming the field).
    """

    alpha: float = 0.0
    alpha_dot: float = 0.0
    h: float = 0.0
    h_dot: float = 0.0
    beta: float = 0.0
    beta_dot: float = 0.0
    u: float | None = None
    q: tuple = ()
    q_dot: tuple = ()

    def __post_init__(self) -> None:
        d = self.__dict__
        for name in _REAL_FIELDS:
            if type(d[name]) is not float:  # (a plain float is kept as it is: the common case, at once)
                object.__setattr__(self, name, real_number(f"BodyState.{name}", d[name]))
        if d["u"] is not None and type(d["u"]) is not float:
            object.__setattr__(self, "u", real_number("BodyState.u", d["u"]))
        for name in ("q", "q_dot"):
            v = d[name]
            if not (type(v) is tuple and all(type(x) is float for x in v)):
                object.__setattr__(self, name, _real_tuple(f"BodyState.{name}", v))

    def as_dict(self) -> dict:
        """The fields by name."""
        return asdict(self)

    def replace(self, **changes) -> "BodyState":
        """A copy with the fields given in ``changes`` replaced."""
        values = self.as_dict()
        values.update(changes)
        return BodyState(**values)

    def validate(self, alpha_limit: float, beta_limit: float, speed_limit: float = math.inf,
                 chord: float = 1.0, n_modes: int | None = None) -> None:
        """Raise ``ValueError`` naming the field and value if this state is not acceptable.

        Parameters
        ----------
        alpha_limit : float
            The largest |alpha| [rad].
        beta_limit : float
            The largest |beta| [rad].
        speed_limit : float, optional
            The largest speed the motion may give the aerofoil [length / time unit].
        chord : float, optional
            The chord [length], the lever of ``alpha_dot`` and ``beta_dot``.
        n_modes : int or None, optional
            The number of entries ``q`` and ``q_dot`` must have (not checked when None).

        Raises
        ------
        ValueError
            Unless every field is a finite real number; |alpha| <= alpha_limit and
            |beta| <= beta_limit [rad]; the forward speed, when given, is positive; the speeds the
            motion gives the aerofoil, |h_dot|, |alpha_dot|·chord, |beta_dot|·chord and u, do not
            exceed ``speed_limit`` [length / time unit]; ``q`` and ``q_dot`` have ``n_modes``
            entries (when given) and every entry is finite.
        """
        for name in ("q", "q_dot"):
            values = getattr(self, name)
            if n_modes is not None and len(values) != n_modes:
                raise ValueError(f"BodyState.{name} = {values!r}: has {len(values)} entries, the solver has "
                                 f"{n_modes} mode{'s' if n_modes != 1 else ''}")
            for j, v in enumerate(values):
                if not math.isfinite(v):
                    raise ValueError(f"BodyState.{name}[{j}] = {v!r}: must be finite")
        d = self.__dict__
        for name in _REAL_FIELDS:
            if not math.isfinite(d[name]):
                raise ValueError(f"BodyState.{name} = {d[name]!r}: must be finite")
        if d["u"] is not None and not math.isfinite(d["u"]):
            raise ValueError(f"BodyState.u = {d['u']!r}: must be finite")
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
        if self.u is not None and not self.u > 0.0:
            raise ValueError(f"BodyState.u = {self.u!r}: the forward speed must be positive")
        for name, scale in (("h_dot", 1.0), ("alpha_dot", chord), ("beta_dot", chord), ("u", 1.0)):
            value = getattr(self, name)
            if value is not None and abs(value) * scale > speed_limit:
                per = " (times the chord)" if scale != 1.0 else ""
                raise ValueError(f"BodyState.{name} = {value!r}: the speed it gives the aerofoil{per} exceeds "
                                 f"the limit {speed_limit:.6g}")


@dataclass(frozen=True)
class Loads:
    """Aerodynamic loads at the end of a step.

    The coefficients are over ½ρU²c (forces) and ½ρU²c² (moments), with U = ``u_ref``; the module
    docstring gives every field's unit and sign.

    Parameters
    ----------
    time : float
        The time of the loads [time unit].
    step : int
        The number of integrated sub-steps.
    cl, cd : float
        Lift (⟂ freestream, positive up) and drag (positive downstream) coefficients.
    cm : float
        Pitching moment coefficient about the pivot, positive nose-up.
    ch : float
        Hinge moment coefficient, positive in the +β sense.
    cn, cs : float
        Normal force (body axes) and leading-edge suction coefficients.
    lesp : float
        The leading-edge suction parameter A0.
    gamma_bound : float
        The bound circulation [length²/time], clockwise positive.
    n_tev, n_lev : int
        The numbers of free trailing- and leading-edge vortices.
    lift, drag : float
        Dimensional forces [force/span].
    moment, hinge_moment : float
        Dimensional moments [force·length/span].
    gamma_tev : float, optional
        Strength of the TEV shed in this step.
    gamma_lev : float, optional
        Strength of the LEV shed in this step (0 if none).
    lev_shed : bool, optional
        True if an LEV was shed in this step.
    q_force : tuple of float, optional
        C_Qj, the modal generalised forces (empty without modes).
    """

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
    q_force: tuple = ()         # C_Qj, the modal generalised forces (empty without modes)

    def as_dict(self) -> dict:
        """The fields by name.

        Returns
        -------
        dict
            Without modes ``q_force`` is left out (every value a plain number, the dictionary of a
            rigid foil's loads as before modes existed).
        """
        d = asdict(self)
        if not self.q_force:
            del d["q_force"]
        return d

    @classmethod
    def field_names(cls) -> tuple[str, ...]:
        """The scalar fields.

        Returns
        -------
        tuple of str
            Every field but ``q_force`` (a tuple): the columns of a history and of a recording's
            step table.
        """
        return tuple(f.name for f in fields(cls) if f.name != "q_force")
