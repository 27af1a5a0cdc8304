"""Prescribed modal coordinates of a flexible camber line, added to a rigid-body motion.

With ``SolverConfig(modes=(φ_1, …, φ_N))`` the camber line deforms by η_def = c Σ q_j φ_j(x/c),
positive up, and every body state must carry ``q`` and ``q_dot`` (N entries each). A structural
model can supply them; without one, a run prescribes them:

* :class:`ModalHarmonic` — q_j(t) = mean_j + amp_j·cos(ωt + phase_j), the same Theodorsen form as
  :class:`ldvm_cosim.motion.Harmonic` (a sine is a phase of −π/2), with the exact rates
  q̇_j = −amp_j ω sin(ωt + phase_j);
* :class:`WithModes` — a motion of :mod:`ldvm_cosim.motion` (heave, pitch, flap) with those q_j
  added to its states;
* :func:`modes_from_dict` — both from a case file's ``[motion.modes]`` table.

The coordinates are dimensionless (η_def/c per unit of φ), the rates per time unit.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

from .aero.state import real_number
from .motion import Constant, Motion

__all__ = ["ModalHarmonic", "WithModes", "modes_from_dict", "MODES_KEYS"]

#: The keys of a ``[motion.modes]`` table (``phase_deg`` in degrees instead of ``phase``).
MODES_KEYS = ("amp", "phase", "phase_deg", "mean", "k", "omega")


def _reals(owner: str, name: str, values) -> tuple:
    """``values`` as a tuple of finite floats; ``ValueError`` naming ``owner.name[j]`` otherwise."""
    if isinstance(values, (str, bytes, dict)) or not hasattr(values, "__iter__"):
        raise ValueError(f"{owner}.{name} = {values!r}: must be a list of real numbers, one per mode")
    out = tuple(real_number(f"{owner}.{name}[{j}]", v) for j, v in enumerate(values))
    for j, v in enumerate(out):
        if not math.isfinite(v):
            raise ValueError(f"{owner}.{name}[{j}] = {v!r}: must be finite")
    return out


@dataclass(frozen=True)
class ModalHarmonic:
    """q_j(t) = mean_j + amp_j·cos(ω t + phase_j) for each mode j; ω [rad/time unit].

    Parameters
    ----------
    amp : sequence of float
        The amplitudes amp_j [dimensionless: η_def = c Σ q_j φ_j], one per mode.
    phase : sequence of float, optional
        The phases [rad] (default zeros).
    mean : sequence of float, optional
        The means (default zeros).
    omega : float or None, optional
        ω [rad/time unit]; may be None only when every amplitude is 0 (a fixed deformation).

    Raises
    ------
    ValueError
        If an entry is not a finite real number (naming it), the sequences differ in length, or
        ``omega`` is not finite and > 0 while an amplitude is not 0.
    """

    amp: tuple
    phase: tuple = ()
    mean: tuple = ()
    omega: float | None = None

    def __post_init__(self):
        """Convert and check the entries (class docstring)."""
        amp = _reals("ModalHarmonic", "amp", self.amp)
        n = len(amp)
        for name in ("phase", "mean"):
            v = getattr(self, name)
            if v is None or (type(v) is tuple and not v):  # the default: zeros
                v = (0.0,) * n
            v = _reals("ModalHarmonic", name, v)
            if len(v) != n:
                raise ValueError(f"ModalHarmonic.{name} = {list(v)!r}: has {len(v)} values, amp has {n} "
                                 f"(one per mode)")
            object.__setattr__(self, name, v)
        object.__setattr__(self, "amp", amp)
        if self.omega is not None:
            w = real_number("ModalHarmonic.omega", self.omega)
            if not (math.isfinite(w) and w > 0):
                raise ValueError(f"ModalHarmonic.omega = {self.omega!r}: must be finite and > 0")
            object.__setattr__(self, "omega", w)
        elif any(a != 0.0 for a in amp):
            raise ValueError("ModalHarmonic.omega = None: a frequency is needed when an amplitude is not 0")

    @property
    def n_modes(self) -> int:
        """The number of modes."""
        return len(self.amp)

    @property
    def period(self) -> float | None:
        """2π/ω [time unit]; None for a fixed deformation (no frequency)."""
        return None if self.omega is None else 2.0 * math.pi / self.omega

    def __call__(self, t: float) -> tuple[tuple, tuple]:
        """``(q, q_dot)`` at ``t``: the values and their exact rates [dimensionless, 1/time unit]."""
        w = self.omega or 0.0
        q, qd = [], []
        for a, ph, m in zip(self.amp, self.phase, self.mean):
            x = w * t + ph
            q.append(m + a * math.cos(x))
            qd.append(-a * w * math.sin(x))
        return tuple(q), tuple(qd)


class WithModes(Motion):
    """A rigid-body ``motion`` whose states also carry the modal coordinates of ``modal``.

    Parameters
    ----------
    motion : Motion
        The heave, pitch and flap (any ``t -> BodyState``).
    modal : ModalHarmonic
        The prescribed q_j(t) (any callable ``t -> (q, q_dot)``).

    Attributes
    ----------
    period : float or None
        The common period: the motion's when the modal part has none or the same one (relative
        difference below 1e-12), the modal part's when the motion is :class:`~ldvm_cosim.motion.Constant`;
        None otherwise (not periodic, or two periods).
    """

    def __init__(self, motion, modal):
        self.motion = motion
        self.modal = modal
        p, pm = getattr(motion, "period", None), getattr(modal, "period", None)
        if pm is None:
            self.period = p
        elif isinstance(motion, Constant):
            self.period = pm
        elif p is not None and abs(p - pm) <= 1e-12 * p:
            self.period = p
        else:
            self.period = None

    def __call__(self, t):
        """The motion's state at ``t`` with ``q`` and ``q_dot`` from the modal part."""
        q, qd = self.modal(t)
        return dataclasses.replace(self.motion(t), q=q, q_dot=qd)

    def __repr__(self) -> str:
        """The two parts."""
        return f"WithModes({self.motion!r}, {self.modal!r})"


def modes_from_dict(d: dict, n_modes: int, motion, chord: float = 1.0, u_ref: float = 1.0) -> WithModes:
    """``motion`` with the modal coordinates of a case file's ``[motion.modes]`` table.

    Keys (lists have one value per mode of ``[solver] modes``, in that order):
    ``amp`` (amplitudes, dimensionless), ``phase_deg`` [deg] or ``phase`` [rad] (default zeros),
    ``mean`` (default zeros), and the frequency as ``k`` (reduced, ωc/2U) or ``omega`` [rad/time
    unit]. Without either, the frequency is the motion's own (harmonic and anderson motions); the
    phases are those of cos(ωt + phase) whatever the motion (so −90° is in phase with an anderson
    heave h0 sin ωt).

    Parameters
    ----------
    d : dict
        The table (not modified).
    n_modes : int
        The number of modes of the solver's configuration.
    motion : Motion
        The rigid-body motion of the ``[motion]`` table.
    chord, u_ref : float, optional
        c and U (for ``k``).

    Returns
    -------
    WithModes
        The motion with modes.

    Raises
    ------
    ValueError
        If the solver has no modes, a key is unknown, neither ``amp`` nor ``mean`` is given, a list
        has not ``n_modes`` finite values, both ``k`` and ``omega`` are given, or a frequency is
        needed (an amplitude is not 0) and neither the table nor the motion has one.
    """
    where = "case [motion.modes]"
    if not isinstance(d, dict):
        raise ValueError(f"{where}: must be a table (amp = [...], phase_deg = [...], mean = [...]), got {d!r}")
    d = dict(d)
    if n_modes == 0:
        raise ValueError(f"{where}: the solver has no modes; give [solver] modes = [...] or drop [motion.modes]")
    bad = sorted(set(d) - set(MODES_KEYS))
    if bad:
        raise ValueError(f"{where}: unknown keys {bad}; known: {list(MODES_KEYS)}")
    if "amp" not in d and "mean" not in d:
        raise ValueError(f"{where}: give amp = [...] (and phase_deg, mean), one value per mode")
    if "phase" in d and "phase_deg" in d:
        raise ValueError(f"{where}: give phase (rad) or phase_deg (deg), not both")
    if "k" in d and "omega" in d:
        raise ValueError(f"{where}: give k (reduced frequency) or omega, not both")
    lists = {}
    for key in ("amp", "phase", "phase_deg", "mean"):
        if key not in d:
            continue
        v = d[key]
        if isinstance(v, (int, float)) and not isinstance(v, bool):
            raise ValueError(f"{where}: {key} = {v!r}: must be a list of {n_modes} values, one per mode")
        values = _reals(where, key, v)
        if len(values) != n_modes:
            raise ValueError(f"{where}: {key} = {list(v)!r} has {len(values)} value{'s' if len(values) != 1 else ''}; "
                             f"[solver] modes has {n_modes} (one value per mode)")
        lists[key] = values
    zeros = (0.0,) * n_modes
    amp = lists.get("amp", zeros)
    phase = tuple(math.radians(p) for p in lists["phase_deg"]) if "phase_deg" in lists else lists.get("phase", zeros)
    omega = None
    if "k" in d:
        k = real_number(f"{where}.k", d["k"])
        if not (math.isfinite(k) and k > 0):
            raise ValueError(f"{where}: k = {d['k']!r}: must be finite and > 0")
        omega = 2.0 * k * u_ref / chord
    elif "omega" in d:
        omega = real_number(f"{where}.omega", d["omega"])
        if not (math.isfinite(omega) and omega > 0):
            raise ValueError(f"{where}: omega = {d['omega']!r}: must be finite and > 0")
    elif any(a != 0.0 for a in amp):
        omega = getattr(motion, "omega", None)
        if omega is None:
            raise ValueError(f"{where}: give k or omega: the motion ({type(motion).__name__}) has no frequency of its own")
    return WithModes(motion, ModalHarmonic(amp, phase, lists.get("mean", zeros), omega))
