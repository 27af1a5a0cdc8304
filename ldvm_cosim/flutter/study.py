"""What a flutter study computes: the section, the method and every option of the runs.

:class:`FlutterStudy` is filled from a case file or the command line (:mod:`.cases`) and run by
:mod:`.workflow`; it is a plain dataclass so that both routes end in the same checked object.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path

from ..structure.parameters import SectionParameters
from ..structure.section import Spring

__all__ = ["FlutterStudy", "METHODS", "DOFS"]

METHODS = ("exact", "jones", "time-domain")
"""The flutter methods: Theodorsen's exact theory, Jones' state space, the coupled time-domain search."""

DOFS = ("h", "alpha", "beta")
"""The section's degrees of freedom in order (heave, pitch, flap); a two-DOF section has the first two."""


@dataclass
class FlutterStudy:
    """What to compute; every field has a command-line option of the same name.

    Attributes
    ----------
    params : SectionParameters
        The section.
    springs : dict, optional
        ``{dof: Spring}``, nonlinear springs per degree of freedom.
    method : str
        One of :data:`METHODS`.
    master : str
        Time-domain search: "implicit" or "explicit".
    dt : float, optional
        The aerofoil step [c/U]; default from ``k_dt`` = k·dt at the linear flutter point.
    k_dt : float
        k·dt at the linear flutter point.
    periods : float
        Run length in linear flutter periods.
    bracket : tuple of float, optional
        The U* pair to search in.
    rtol : float
        The bracket width to converge to.
    max_runs : int
        The largest number of runs.
    alpha0 : float
        Initial pitch perturbation [rad].
    merge_beyond, remove_beyond : float, optional
        Wake management [chords].
    merge_tolerance : float
        Wake management.
    lesp_crit : float, optional
        Limit cycles are run with it.
    lco_speeds : list of float, optional
        U* of the limit cycles; default ``lco_factor`` × the flutter speed found.
    lco_factor : float
        See ``lco_speeds``.
    lco_alpha0 : float
        Initial pitch of the limit cycles [rad].
    lco_duration : float, optional
        [c/U]; default ``lco_periods`` pitch periods 2π/ω_α.
    lco_periods : float
        See ``lco_duration``.
    lco_dt : float
        [c/U].
    lco_master : str
        "implicit" or "explicit".
    lco_merge_beyond, lco_remove_beyond : float, optional
        Far-wake management of those runs [chords].
    record : Path, optional
        An .mcap path; one file per speed, suffixed when there are several.
    snapshot_every : int
        A wake snapshot every that many steps in the recording.
    plot_dir : Path, optional
        Write the figures there.
    response_factors : tuple of float
        The response figure shows two extra runs at these × the flutter speed found.
    response_periods : float, optional
        Their length in linear flutter periods (default twice ``periods``).
    solver_options : dict
        SolverConfig options of the aerofoil.
    """

    params: SectionParameters
    springs: dict | None = None
    method: str = "exact"
    master: str = "implicit"
    dt: float | None = None
    k_dt: float = 0.02
    periods: float = 10.0
    bracket: tuple[float, float] | None = None
    rtol: float = 2e-3
    max_runs: int = 10
    alpha0: float = 0.01
    merge_beyond: float | None = None
    remove_beyond: float | None = None
    merge_tolerance: float = 1e-4
    lesp_crit: float | None = None
    lco_speeds: list[float] | None = None
    lco_factor: float = 1.33
    lco_alpha0: float = math.radians(10.0)
    lco_duration: float | None = None
    lco_periods: float = 40.0
    lco_dt: float = 0.015
    lco_master: str = "implicit"
    lco_merge_beyond: float | None = 6.0
    lco_remove_beyond: float | None = 40.0
    record: Path | None = None
    snapshot_every: int = 100
    plot_dir: Path | None = None
    response_factors: tuple[float, ...] = (0.95, 1.05)
    response_periods: float | None = None
    solver_options: dict = field(default_factory=dict)

    def validate(self) -> None:
        """Check every field, so that a bad option is named before any run starts.

        Raises
        ------
        ValueError
            Naming the first field out of range (or two fields that do not go together).
        """
        if self.method not in METHODS:
            raise ValueError(f"method = {self.method!r}: must be one of {', '.join(METHODS)}")
        for name in ("master", "lco_master"):
            if getattr(self, name) not in ("implicit", "explicit"):
                raise ValueError(f"{name} = {getattr(self, name)!r}: must be 'implicit' or 'explicit'")
        positive = ("k_dt", "periods", "rtol", "alpha0", "lco_factor", "lco_alpha0", "lco_periods", "lco_dt",
                    "merge_tolerance")
        for name in positive:
            v = getattr(self, name)
            if not (isinstance(v, (int, float)) and math.isfinite(v) and v > 0):
                raise ValueError(f"{name} = {v!r}: must be a finite number > 0")
        for name in ("dt", "lesp_crit", "lco_duration", "response_periods", "merge_beyond", "remove_beyond",
                     "lco_merge_beyond",
                     "lco_remove_beyond"):
            v = getattr(self, name)
            if v is not None and not (isinstance(v, (int, float)) and math.isfinite(v) and v > 0):
                raise ValueError(f"{name} = {v!r}: must be a finite number > 0 (or not given)")
        if int(self.snapshot_every) != self.snapshot_every or self.snapshot_every < 1:
            raise ValueError(f"snapshot_every = {self.snapshot_every!r}: must be an integer >= 1")
        if int(self.max_runs) != self.max_runs or self.max_runs < 2:
            raise ValueError(f"max_runs = {self.max_runs!r}: must be an integer >= 2")
        if self.bracket is not None:
            lo, hi = self.bracket
            if not (0 < lo < hi):
                raise ValueError(f"bracket = {self.bracket!r}: needs 0 < low < high")
        for f in self.response_factors:
            if not (math.isfinite(f) and f > 0):
                raise ValueError(f"response_factors: {f!r}: must be > 0")
        if self.lco_speeds is not None:
            for u in self.lco_speeds:
                if not (math.isfinite(u) and u > 0):
                    raise ValueError(f"lco_speeds: U* = {u!r}: must be > 0")
        if self.alpha0 > math.radians(5.0):
            raise ValueError(f"alpha0 = {math.degrees(self.alpha0):.3g} deg: the flutter search needs a small "
                             "perturbation (<= 5 deg); large ones are for the limit cycles (lco_alpha0)")
        if self.record is not None and self.lesp_crit is None:
            raise ValueError("record: only the limit-cycle runs are recorded; give lesp_crit")

    @property
    def springs_tuple(self):
        """The nonlinear springs per degree of freedom of the section, in the order the coupled run takes them.

        A linear one where none is given; None for a linear section.
        """
        if not self.springs:
            return None
        return tuple(self.springs.get(d, Spring()) for d in DOFS[: self.params.ndof])
