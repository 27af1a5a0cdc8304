"""Which cycles to average, and whether the run has become periodic.

The cycle analysis (:func:`ldvm_cosim.analysis.cycle_analysis`) averages over the cycles it is told.
A study needs the choice made for it and reported: the first cycle carries the starting vortex, and a
run with leading-edge shedding may never become exactly periodic.

:func:`periodic_analysis` computes CT and CP of every complete cycle, drops the first ``skip``
cycles and, if the run is periodic, drops further cycles from the start while they differ from the
last cycle by more than ``tol`` (relative to the last cycle's |CP|, the scale of both CT and CP: CT
may pass through zero); it averages the remaining ones. A run that is not periodic is averaged over
every cycle after the first ``skip``. It reports:

* ``cycles`` — (first, last) averaged, 1-based inclusive;
* ``change`` — max(|ΔCT|, |ΔCP|) / |CP| between the last two cycles: the periodicity measure;
* ``spread`` — max deviation of the averaged cycles' CT, CP from their mean, over |CP|;
* ``periodic`` — ``change <= tol``;
* ``ct_stderr``, ``cp_stderr``, ``eta_stderr`` — standard errors of the means over the averaged
  cycles, serial correlation included (:func:`ldvm_cosim.analysis.mean_stderr`; NaN with fewer
  than 4 averaged cycles).

Conventions as in :mod:`ldvm_cosim.analysis`: CT = −mean Cd, CP = −mean(Cl ḣ/U + Cm α̇ c/U +
Ch β̇ c/U), η = CT/CP; coefficients over ½ρU²c (forces), ½ρU³c (power).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..analysis import CycleAnalysis, cycle_analysis

__all__ = ["PeriodicAnalysis", "periodic_analysis", "count_cycles"]


@dataclass(frozen=True)
class PeriodicAnalysis:
    """The cycle analysis over the automatically chosen cycles, with the periodicity check.

    Attributes
    ----------
    analysis : CycleAnalysis
        The cycle analysis (:func:`ldvm_cosim.analysis.cycle_analysis`) over the averaged cycles.
    cycles : tuple of int
        (first, last) averaged, 1-based inclusive.
    n_complete : int
        The number of complete cycles in the record.
    change : float
        max(|ΔCT|, |ΔCP|) / |CP| between the last two cycles: the periodicity measure (NaN with fewer
        than two cycles).
    spread : float
        Max deviation of the averaged cycles' CT, CP from their mean, over |CP|.
    periodic : bool
        ``change <= tol``.
    tol : float
        The periodicity tolerance, relative to |CP|.
    """

    analysis: CycleAnalysis
    cycles: tuple[int, int]
    n_complete: int
    change: float
    spread: float
    periodic: bool
    tol: float

    @property
    def ct(self) -> float:
        """Mean thrust coefficient CT = −mean Cd over the averaged cycles."""
        return self.analysis.ct

    @property
    def cp(self) -> float:
        """Mean power coefficient CP over the averaged cycles (over ½ρU³c)."""
        return self.analysis.cp

    @property
    def eta(self) -> float:
        """Propulsive efficiency η = CT/CP."""
        return self.analysis.eta

    def as_row(self) -> dict:
        """Flat dict for a results table.

        Returns
        -------
        dict
            ``ct``, ``cp``, ``eta``, ``cp_heave``, ``cp_pitch``, ``cp_flap``, ``first_cycle``,
            ``last_cycle``, ``n_cycles``, ``cycle_change``, ``cycle_spread``, ``periodic``,
            ``ct_stderr``, ``cp_stderr``, ``eta_stderr``.
        """
        a = self.analysis
        return {"ct": a.ct, "cp": a.cp, "eta": a.eta, "cp_heave": a.cp_heave, "cp_pitch": a.cp_pitch,
                "cp_flap": a.cp_flap, "first_cycle": self.cycles[0], "last_cycle": self.cycles[1],
                "n_cycles": self.n_complete, "cycle_change": self.change, "cycle_spread": self.spread,
                "periodic": self.periodic, "ct_stderr": a.ct_stderr, "cp_stderr": a.cp_stderr,
                "eta_stderr": a.eta_stderr}


def count_cycles(hist, period: float, t_start: float = 0.0) -> int:
    """Number of complete cycles of ``period`` in the record.

    Parameters
    ----------
    hist : mapping
        The history; its ``t`` column [c/U] is used.
    period : float
        The period of the motion [c/U].
    t_start : float, optional
        Time the first cycle starts [c/U].

    Returns
    -------
    int
        ⌊(t_end − t_start)/period⌋, with a round-off margin of 1e-9 cycles.
    """
    t_end = float(np.asarray(hist["t"])[-1])
    return int(math.floor((t_end - t_start) / period + 1e-9))


def periodic_analysis(hist, period: float, skip: int = 1, tol: float = 0.01, cycles: tuple[int, int] | None = None,
                      chord: float = 1.0, u_ref: float = 1.0, t_start: float = 0.0) -> PeriodicAnalysis:
    """Cycle-averaged CT, CP, η over automatically chosen cycles.

    The choice of cycles is the one of the module docstring: ``skip`` cycles are always dropped (at
    least one cycle is kept) and, if the run is periodic, further cycles from the start while they
    differ from the last one by more than ``tol``; a run that is not periodic is averaged over every
    cycle after ``skip``. ``cycles=(first, last)`` fixes the window instead (the periodicity measures
    are still reported).

    Parameters
    ----------
    hist : mapping
        The history (columns as for :func:`ldvm_cosim.analysis.cycle_analysis`).
    period : float
        The period of the motion [c/U].
    skip : int, optional
        Cycles always dropped from the start (the first carries the starting vortex).
    tol : float, optional
        Periodicity tolerance, relative to |CP| of the last cycle.
    cycles : tuple of int, optional
        (first, last), 1-based inclusive: a fixed window.
    chord : float, optional
        c [length].
    u_ref : float, optional
        U [length/time].
    t_start : float, optional
        Time the first cycle starts [c/U].

    Returns
    -------
    PeriodicAnalysis
        The analysis over the chosen cycles and the periodicity measures.

    Raises
    ------
    ValueError
        If ``skip`` is not an integer >= 0, ``tol`` is not a finite positive number, or the record is
        shorter than one period.
    """
    if not (isinstance(skip, int) and skip >= 0):
        raise ValueError(f"periodic_analysis: skip = {skip!r}: must be an integer >= 0")
    if not (math.isfinite(tol) and tol > 0):
        raise ValueError(f"periodic_analysis: tol = {tol!r}: must be > 0")
    n = count_cycles(hist, period, t_start)
    if n < 1:
        raise ValueError(f"periodic_analysis: the record is shorter than one period ({period:.4g})")
    every = cycle_analysis(hist, period, cycles=(1, n), chord=chord, u_ref=u_ref, t_start=t_start)
    ct_c, cp_c = every.per_cycle["ct"], every.per_cycle["cp"]
    scale = max(abs(float(cp_c[-1])), 1e-12)
    change = math.nan if n < 2 else float(max(abs(ct_c[-1] - ct_c[-2]), abs(cp_c[-1] - cp_c[-2])) / scale)
    periodic = bool(n >= 2 and change <= tol)
    if cycles is None:
        first = min(skip + 1, n)
        # a periodic run: drop the start-up cycles that still differ from the last one; a run that
        # is not periodic (LEV shedding may never settle) is averaged over every cycle after ``skip``
        while periodic and first < n and max(abs(ct_c[first - 1] - ct_c[-1]),
                                             abs(cp_c[first - 1] - cp_c[-1])) > tol * scale:
            first += 1
        cycles = (first, n)
    first, last = cycles
    res = cycle_analysis(hist, period, cycles=(first, last), chord=chord, u_ref=u_ref, t_start=t_start)
    sel_ct, sel_cp = ct_c[first - 1:last], cp_c[first - 1:last]
    spread = float(max(np.max(np.abs(sel_ct - res.ct)), np.max(np.abs(sel_cp - res.cp))) / scale)
    return PeriodicAnalysis(res, (first, last), n, change, spread, periodic, tol)
