"""Vertical gust profiles: the gust velocity reaching the leading edge as a function of time.

Every profile is a callable ``gust(t) -> float``: w (positive up), in the solver's velocity unit
(that of ``u_ref``), at the leading edge at time t. Since the gust is frozen and convected with the
freestream (``docs/formulation.md`` §14), a profile in time is also the gust's shape in space: what
reaches the leading edge at t lies U(t − t') upstream of what reached it at t'.

* :class:`SharpEdged` — 0, then ``amplitude`` from ``start`` on (Küssner's case);
* :class:`OneMinusCosine` — w = A/2 (1 − cos(π d/H)) while the distance d = U(t − start) since the
  gust's start is in [0, 2H]; H = ``length`` × chord is the gradient length (the distance to the peak);
* :class:`Harmonic` — A cos(ω (t − start) + phase) from ``start`` on (0 before); from the reduced
  frequency k = ωc/(2U) with :meth:`Harmonic.from_k` (Sears' case);
* :class:`Tabulated` — linear between the points of a table (a CSV of time and velocity), the first
  and last values held outside it.
"""

from __future__ import annotations

import csv
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

__all__ = ["Gust", "SharpEdged", "OneMinusCosine", "Harmonic", "Tabulated", "gust_from_dict", "GUST_KINDS"]


class Gust:
    """Interface: ``gust(t) -> w`` at the leading edge (see the module docstring)."""

    def __call__(self, t: float) -> float:  # pragma: no cover - interface
        """The gust velocity w [velocity unit of ``u_ref``, positive up] at the leading edge at time ``t``."""
        raise NotImplementedError


@dataclass(frozen=True)
class SharpEdged(Gust):
    """A sharp-edged gust: 0 before ``start``, ``amplitude`` from ``start`` on.

    Parameters
    ----------
    amplitude : float
        The gust velocity, positive up [velocity unit of ``u_ref``].
    start : float
        When the gust front reaches the leading edge [time unit].
    """

    amplitude: float
    start: float = 0.0

    def __call__(self, t):
        """w(t): ``amplitude`` for t >= ``start``, else 0."""
        return float(self.amplitude) if t >= self.start else 0.0


@dataclass(frozen=True)
class OneMinusCosine(Gust):
    """A 1 − cos gust: w = A/2 (1 − cos(π d / (H c))) for 0 ≤ d ≤ 2 H c, d = U (t − start), else 0.

    Parameters
    ----------
    amplitude : float
        The peak velocity A, positive up [velocity unit of ``u_ref``].
    length : float
        The gradient length H in chords (the distance from the gust's start to its peak).
    start : float
        When the gust's start reaches the leading edge [time unit].
    chord, u_ref : float
        The solver's chord and reference speed (to turn the length into a time).

    Raises
    ------
    ValueError
        If ``length`` is not finite and > 0.
    """

    amplitude: float
    length: float
    start: float = 0.0
    chord: float = 1.0
    u_ref: float = 1.0

    def __post_init__(self):
        """Check that the gradient length is finite and > 0."""
        if not (math.isfinite(self.length) and self.length > 0):
            raise ValueError(f"gust length = {self.length!r}: must be finite and > 0 (chords)")

    @property
    def duration(self) -> float:
        """How long the gust takes to pass the leading edge: 2 H c / U."""
        return 2.0 * self.length * self.chord / self.u_ref

    def __call__(self, t):
        """w(t) = A/2 (1 − cos(π d/(H c))) with d = U (t − start) in [0, 2 H c], else 0."""
        d = self.u_ref * (t - self.start)
        span = self.length * self.chord
        if d < 0.0 or d > 2.0 * span:
            return 0.0
        return 0.5 * float(self.amplitude) * (1.0 - math.cos(math.pi * d / span))


@dataclass(frozen=True)
class Harmonic(Gust):
    """A harmonic gust: A cos(ω (t − start) + phase) from ``start`` on, 0 before.

    Parameters
    ----------
    amplitude : float
        A, positive up.
    omega : float
        ω [rad per time unit]; see :meth:`from_k`.
    phase : float
        [rad]; −π/2 gives A sin(ω (t − start)), which starts from 0.
    start : float
        When the gust begins at the leading edge.
    """

    amplitude: float
    omega: float
    phase: float = 0.0
    start: float = 0.0

    @classmethod
    def from_k(cls, k: float, amplitude: float, chord: float = 1.0, u_ref: float = 1.0, phase: float = 0.0,
               start: float = 0.0) -> "Harmonic":
        """From the reduced frequency k = ω c / (2 U).

        Parameters
        ----------
        k : float
            The reduced frequency.
        amplitude : float
            A, positive up.
        chord, u_ref : float, optional
            c and U (ω = 2 k U / c).
        phase : float, optional
            [rad].
        start : float, optional
            When the gust begins at the leading edge.

        Returns
        -------
        Harmonic
            The gust.
        """
        return cls(amplitude, 2.0 * k * u_ref / chord, phase, start)

    @property
    def period(self) -> float:
        """The period 2π/ω [time unit]."""
        return 2.0 * math.pi / self.omega

    def __call__(self, t):
        """w(t) = A cos(ω (t − start) + phase) for t >= ``start``, else 0."""
        if t < self.start:
            return 0.0
        return float(self.amplitude) * math.cos(self.omega * (t - self.start) + self.phase)


class Tabulated(Gust):
    """A gust from a table: linear between points, the end values held outside.

    Parameters
    ----------
    time, velocity : array_like
        Strictly increasing times and the gust velocity there (at least two points).

    Raises
    ------
    ValueError
        If the arrays are not 1-D of the same length (at least 2), not finite, or the times do not
        increase strictly.
    """

    def __init__(self, time, velocity):
        t = np.asarray(time, dtype=float)
        w = np.asarray(velocity, dtype=float)
        if t.ndim != 1 or t.shape != w.shape or t.size < 2:
            raise ValueError("tabulated gust: time and velocity must be 1-D of the same length (at least 2)")
        if not (np.all(np.isfinite(t)) and np.all(np.isfinite(w))):
            raise ValueError("tabulated gust: time and velocity must be finite")
        if np.any(np.diff(t) <= 0):
            raise ValueError("tabulated gust: time must increase strictly")
        self.time, self.velocity = t, w

    @classmethod
    def from_csv(cls, path, time_column: str = "time", velocity_column: str = "velocity") -> "Tabulated":
        """A CSV file with a header naming the two columns (default ``time`` and ``velocity``).

        Parameters
        ----------
        path : str or Path
            The CSV file.
        time_column, velocity_column : str, optional
            The names of the time and the velocity columns.

        Returns
        -------
        Tabulated
            The gust.

        Raises
        ------
        FileNotFoundError
            If there is no such file.
        ValueError
            If the file has no rows, lacks a column, or a cell is not a number (or as for the class).
        """
        path = Path(path)
        if not path.is_file():
            raise FileNotFoundError(f"tabulated gust: path {str(path)!r}: no such file")
        with open(path, newline="") as f:
            rows = list(csv.DictReader(f))
        if not rows:
            raise ValueError(f"tabulated gust: {str(path)!r} has no rows")
        for col in (time_column, velocity_column):
            if col not in rows[0]:
                raise ValueError(f"tabulated gust: {str(path)!r} has no column {col!r} (columns: {list(rows[0])})")
        try:
            t = [float(r[time_column]) for r in rows]
            w = [float(r[velocity_column]) for r in rows]
        except (TypeError, ValueError) as exc:
            raise ValueError(f"tabulated gust: {str(path)!r}: not a number ({exc})") from None
        return cls(t, w)

    def __call__(self, t):
        """w(t), linear between the table's points, the end values held outside."""
        return float(np.interp(t, self.time, self.velocity))


GUST_KINDS = ("sharp", "one_minus_cosine", "harmonic", "tabulated")

_KEYS = {
    "sharp": ({"amplitude"}, {"start"}),
    "one_minus_cosine": ({"amplitude", "length"}, {"start"}),
    "harmonic": ({"amplitude"}, {"k", "omega", "phase", "phase_deg", "start"}),
    "tabulated": ({"path"}, {"time_column", "velocity_column"}),
}


def _number(kind, key, value):
    """A ``[gust]`` value as a float.

    Raises
    ------
    ValueError
        If it is not a finite number (booleans refused), naming the key.
    """
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        raise ValueError(f"case [gust] ({kind}): {key} = {value!r}: expected a finite number")
    return float(value)


def gust_from_dict(d: dict, chord: float = 1.0, u_ref: float = 1.0, base: Path | None = None) -> Gust:
    """A gust from a case file's ``[gust]`` section: ``kind`` and that kind's parameters.

    * ``sharp``: ``amplitude``, ``start`` (0);
    * ``one_minus_cosine`` (or ``1-cos``): ``amplitude``, ``length`` (H, chords), ``start`` (0);
    * ``harmonic``: ``amplitude``, ``k`` (reduced frequency ωc/2U) or ``omega``, ``phase`` [rad] or
      ``phase_deg`` (0), ``start`` (0);
    * ``tabulated``: ``path`` (a CSV, relative to ``base``), ``time_column`` ("time"),
      ``velocity_column`` ("velocity").

    Velocities in the unit of ``u_ref``, times in the solver's.

    Parameters
    ----------
    d : dict
        The ``[gust]`` section (not modified).
    chord, u_ref : float, optional
        The solver's chord and reference speed.
    base : Path, optional
        The folder a relative ``path`` is taken from.

    Returns
    -------
    Gust
        The profile.

    Raises
    ------
    ValueError
        For unknown or missing keys and values of the wrong kind, naming the parameter (also: both or
        neither of ``k`` and ``omega``, both ``phase`` and ``phase_deg``, a length, k or ω not > 0).
    FileNotFoundError
        If a tabulated gust's file does not exist.
    """
    d = dict(d)
    kind = d.pop("kind", None)
    if kind in ("1-cos", "1-cosine", "one-minus-cosine"):
        kind = "one_minus_cosine"
    if kind not in _KEYS:
        raise ValueError(f"case [gust]: kind = {kind!r}: expected one of {list(GUST_KINDS)}")
    need, opt = _KEYS[kind]
    missing = sorted(need - set(d))
    if missing:
        raise ValueError(f"case [gust] ({kind}): missing {missing}")
    unknown = sorted(set(d) - need - opt)
    if unknown:
        raise ValueError(f"case [gust] ({kind}): unknown keys {unknown}; known: {sorted(need | opt)}")
    if kind == "tabulated":
        path = Path(d["path"])
        if not path.is_absolute() and base is not None:
            path = base / path
        return Tabulated.from_csv(path, str(d.get("time_column", "time")), str(d.get("velocity_column", "velocity")))
    amp = _number(kind, "amplitude", d["amplitude"])
    start = _number(kind, "start", d.get("start", 0.0))
    if kind == "sharp":
        return SharpEdged(amp, start)
    if kind == "one_minus_cosine":
        length = _number(kind, "length", d["length"])
        if length <= 0:
            raise ValueError(f"case [gust] ({kind}): length = {length!r}: must be > 0 (chords)")
        return OneMinusCosine(amp, length, start, chord, u_ref)
    if ("k" in d) == ("omega" in d):
        raise ValueError("case [gust] (harmonic): give exactly one of k and omega")
    if "phase" in d and "phase_deg" in d:
        raise ValueError("case [gust] (harmonic): give phase or phase_deg, not both")
    phase = _number(kind, "phase", d["phase"]) if "phase" in d else math.radians(
        _number(kind, "phase_deg", d.get("phase_deg", 0.0)))
    if "k" in d:
        k = _number(kind, "k", d["k"])
        if k <= 0:
            raise ValueError(f"case [gust] (harmonic): k = {k!r}: must be > 0")
        return Harmonic.from_k(k, amp, chord, u_ref, phase, start)
    omega = _number(kind, "omega", d["omega"])
    if omega <= 0:
        raise ValueError(f"case [gust] (harmonic): omega = {omega!r}: must be > 0")
    return Harmonic(amp, omega, phase, start)
