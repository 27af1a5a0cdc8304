"""The flutter workflow behind ``ldvm-cosim flutter``: a section in, flutter speed (and limit cycles) out.

A study (:class:`FlutterStudy`) is a section (:class:`~ldvm_cosim.structure.SectionParameters`,
optional nonlinear springs) and a method:

* ``exact`` — Theodorsen's theory (k-method / flutter determinant), :func:`~.linear.flutter_exact`;
* ``jones`` — Jones' approximation of Wagner's function as a state space, :func:`~.linear.flutter_jones`;
* ``time-domain`` — the coupled LDVM + typical-section simulation, :func:`~.time_domain.find_flutter_speed`,
  reported next to the exact prediction; with ``lesp_crit`` set, runs above the flutter speed with
  LEV shedding on, started from a large perturbation, and their limit cycles
  (:func:`~.time_domain.limit_cycle`), optionally recorded to MCAP.

Case files (TOML)::

    [section]              # SectionParameters fields; kappa = 1/mu may replace mu
    mu = 20.0
    a = -0.3               # semichords from mid-chord (pivot x_p/c = (1 + a)/2)
    x_alpha = 0.05
    r_alpha2 = 0.25
    omega_h = 1.0          # omega_h / omega_alpha
    # c, x_beta, r_beta2, omega_beta (omega_beta / omega_alpha) for a flap; zeta_h, zeta_alpha, zeta_beta

    [springs.alpha]        # optional, per DOF (h, alpha, beta): cubic stiffening and freeplay
    cubic = 0.0
    freeplay = 0.0

    [flutter]              # any FlutterStudy field (method, master, k_dt, periods, lesp_crit, ...);
    method = "time-domain" # angles as *_deg keys: alpha0_deg, lco_alpha0_deg
    lesp_crit = 0.11
    lco_speeds = [0.934]

    [solver]               # SolverConfig options of the aerofoil (n_nodes, scheme, ...), not pivot/hinge

The result is a plain dict (JSON-able) with at least ``flutter_speed`` (U* = U/(bω_α)),
``reduced_frequency`` (k = ωb/U) and ``frequency_ratio`` (ω/ω_α).
"""

from __future__ import annotations

import math
import sys
from dataclasses import dataclass, field, fields
from pathlib import Path

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover
    import tomli as tomllib

import numpy as np

from ..aero.config import WakeManagement
from ..aero.state import BodyState
from ..structure.parameters import SectionParameters
from ..structure.section import Spring

__all__ = ["FlutterStudy", "METHODS", "load_study", "study_from_dict", "section_from_dict", "run_study",
           "run_limit_cycle", "history_from_recording", "format_report", "plot_growth_rates", "plot_responses",
           "plot_limit_cycle"]

METHODS = ("exact", "jones", "time-domain")
_SECTION_KEYS = {f.name for f in fields(SectionParameters)} | {"kappa"}
_DOFS = ("h", "alpha", "beta")


@dataclass
class FlutterStudy:
    """What to compute; every field has a command-line option of the same name.

    Time-domain search: ``master`` ("implicit"/"explicit"), ``dt`` (aerofoil step, c/U; default from
    ``k_dt`` = k·dt at the linear flutter point), ``periods`` (run length in linear flutter periods),
    ``bracket`` (U* pair), ``rtol`` (bracket width), ``max_runs``, ``alpha0`` (initial pitch
    perturbation, rad), wake management (``merge_beyond``, ``remove_beyond`` [chords],
    ``merge_tolerance``). Limit cycles (with ``lesp_crit``): ``lco_speeds`` (U*; default
    ``lco_factor`` × the flutter speed found), ``lco_alpha0`` (rad), ``lco_duration`` (c/U; default
    ``lco_periods`` pitch periods 2π/ω_α), ``lco_dt`` (c/U), ``lco_master``, far-wake management of
    those runs (``lco_merge_beyond``, ``lco_remove_beyond`` [chords]), ``record`` (an .mcap path; one
    file per speed, suffixed when there are several) with a wake snapshot every ``snapshot_every``
    steps. ``plot_dir``: write the figures there; the response figure shows two extra runs at
    ``response_factors`` × the flutter speed found, ``response_periods`` linear flutter periods long
    (default twice ``periods``).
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
        if not self.springs:
            return None
        return tuple(self.springs.get(d, Spring()) for d in _DOFS[: self.params.ndof])


# --------------------------------------------------------------------------------------------------
# Input
# --------------------------------------------------------------------------------------------------


def section_from_dict(d: dict) -> SectionParameters:
    """SectionParameters from a dict (case file ``[section]`` or options); ``kappa`` may replace ``mu``."""
    d = {k: v for k, v in d.items() if v is not None}
    unknown = sorted(set(d) - _SECTION_KEYS)
    if unknown:
        raise ValueError(f"section: unknown parameters {unknown}; known: {sorted(_SECTION_KEYS)}")
    if "kappa" in d:
        if "mu" in d:
            raise ValueError("section: give mu or kappa (= 1/mu), not both")
        kappa = float(d.pop("kappa"))
        if not (math.isfinite(kappa) and kappa > 0):
            raise ValueError(f"section: kappa = {kappa!r}: must be > 0")
        d["mu"] = 1.0 / kappa
    missing = [k for k in ("mu", "a", "x_alpha", "r_alpha2", "omega_h") if k not in d]
    if missing:
        options = ", ".join("--" + m.replace("_", "-") for m in missing)
        raise ValueError(f"section: missing {', '.join(missing)} (options {options})")
    flap = [k for k in ("r_beta2", "omega_beta") if k in d]
    if flap and "c" not in d:
        raise ValueError(f"section: {', '.join(flap)} given without the hinge position c")
    values = {}
    for k, v in d.items():
        try:
            values[k] = float(v)
        except (TypeError, ValueError):
            raise ValueError(f"section: {k} = {v!r}: not a number") from None
    return SectionParameters(**values)


def springs_from_dict(d: dict | None, ndof: int) -> dict | None:
    if not d:
        return None
    out = {}
    for name, spec in d.items():
        if name not in _DOFS[:ndof]:
            raise ValueError(f"springs: unknown degree of freedom {name!r}; this section has {list(_DOFS[:ndof])}")
        if not isinstance(spec, dict):
            raise ValueError(f"springs.{name} = {spec!r}: give a table with cubic and/or freeplay")
        bad = sorted(set(spec) - {"cubic", "freeplay"})
        if bad:
            raise ValueError(f"springs.{name}: unknown keys {bad}; known: ['cubic', 'freeplay']")
        out[name] = Spring(**{k: float(v) for k, v in spec.items()})
    return out


def load_study(path: str | Path, **overrides) -> FlutterStudy:
    """A :class:`FlutterStudy` from a TOML case file (see the module docstring), with overrides."""
    path = Path(path)
    if not path.is_file():
        raise FileNotFoundError(f"case file {str(path)!r}: no such file")
    try:
        raw = tomllib.loads(path.read_text())
    except tomllib.TOMLDecodeError as exc:
        raise ValueError(f"case file {str(path)!r}: not valid TOML ({exc})") from None
    return study_from_dict(raw, base=path.parent, **overrides)


def study_from_dict(raw: dict, base: Path | None = None, section_overrides: dict | None = None,
                    spring_overrides: dict | None = None, **overrides) -> FlutterStudy:
    unknown = sorted(set(raw) - {"section", "springs", "flutter", "solver"})
    if unknown:
        raise ValueError(f"case file: unknown sections {unknown}; known: ['flutter', 'section', 'solver', 'springs']")
    sec = dict(raw.get("section", {}))
    sec.update({k: v for k, v in (section_overrides or {}).items() if v is not None})
    params = section_from_dict(sec)
    springs = springs_from_dict(raw.get("springs"), params.ndof) or {}
    for (dof, key), v in (spring_overrides or {}).items():
        if v is None:
            continue
        if dof not in _DOFS[: params.ndof]:
            raise ValueError(f"--{key} {dof}: this section has no {dof} degree of freedom")
        old = springs.get(dof, Spring())
        springs[dof] = Spring(**{**{"cubic": old.cubic, "freeplay": old.freeplay}, key: float(v)})
    opts = dict(raw.get("flutter", {}))
    for key in ("alpha0", "lco_alpha0"):
        if f"{key}_deg" in opts:
            opts[key] = math.radians(float(opts.pop(f"{key}_deg")))
    opts.update({k: v for k, v in overrides.items() if v is not None})
    known = {f.name for f in fields(FlutterStudy)} - {"params", "springs", "solver_options"}
    bad = sorted(set(opts) - known)
    if bad:
        raise ValueError(f"case [flutter]: unknown keys {bad}; known: {sorted(known)}")
    for key in ("record", "plot_dir"):
        if opts.get(key) is not None:
            p = Path(opts[key])
            opts[key] = p if p.is_absolute() or base is None or key in overrides else base / p
    if opts.get("bracket") is not None:
        opts["bracket"] = tuple(float(x) for x in opts["bracket"])
    if opts.get("response_factors") is not None:
        v = opts["response_factors"]
        opts["response_factors"] = tuple(float(x) for x in (v if isinstance(v, (list, tuple)) else [v]))
    if opts.get("lco_speeds") is not None:
        v = opts["lco_speeds"]
        opts["lco_speeds"] = [float(x) for x in (v if isinstance(v, (list, tuple)) else [v])]
    solver = dict(raw.get("solver", {}))
    for k in ("pivot", "hinge"):
        if k in solver:
            raise ValueError(f"case [solver]: {k} comes from the section (a, c); remove it")
    study = FlutterStudy(params=params, springs=springs or None, solver_options=solver, **opts)
    study.validate()
    return study


# --------------------------------------------------------------------------------------------------
# The work
# --------------------------------------------------------------------------------------------------


def _linear(params, method):
    """Flutter by the linear ``method`` ("exact" or "jones"), with the static divergence speed and
    which of the two instabilities comes first (``instability``)."""
    from .linear import divergence_speed, flutter_exact, flutter_jones

    try:
        r = flutter_exact(params)
        if method == "jones":
            r = flutter_jones(params, u_max=max(20.0, 3.0 * r.flutter_speed))
    except RuntimeError:
        u_div = divergence_speed(params)
        if u_div is None:
            raise
        # no dynamic instability in range, but the section diverges: report that
        return {"flutter_speed": None, "reduced_frequency": None, "frequency_ratio": None, "method": method,
                "divergence_speed": u_div, "instability": "divergence"}
    u_div = r.divergence_speed
    if r.reduced_frequency == 0.0 and u_div is not None and abs(r.flutter_speed - u_div) <= 1e-6 * u_div:
        first = "divergence"  # Jones' eigenvalue crossing was a real one: divergence, not flutter
    else:
        first = "divergence" if u_div is not None and u_div < r.flutter_speed else "flutter"
    return {"flutter_speed": r.flutter_speed, "reduced_frequency": r.reduced_frequency,
            "frequency_ratio": r.frequency_ratio, "method": method, "divergence_speed": u_div,
            "instability": first}


def _wake(merge_beyond, remove_beyond, tol):
    if merge_beyond is None and remove_beyond is None:
        return None
    return WakeManagement(remove_beyond=remove_beyond, merge_beyond=merge_beyond, merge_tolerance=tol)


def run_study(study: FlutterStudy, progress: bool = True, log=None) -> dict:
    """Run ``study``; returns the JSON-able result (see the module docstring)."""
    study.validate()
    say = log or (lambda msg: None)
    params = study.params
    out: dict = {"section": {k: v for k, v in params.__dict__.items()}, "method": study.method}
    if study.springs:
        out["springs"] = {k: {"cubic": s.cubic, "freeplay": s.freeplay} for k, s in study.springs.items()}
    figures: list[str] = []
    if study.method in ("exact", "jones"):
        out.update(_linear(params, study.method))
        if study.lesp_crit is not None and out["flutter_speed"] is not None:
            out["limit_cycles"] = _limit_cycles(study, out["flutter_speed"], progress, say, figures)
        if figures:
            out["figures"] = figures
        return out

    from .time_domain import find_flutter_speed

    lin = _linear(params, "exact")
    if lin["flutter_speed"] is None:
        raise ValueError(f"the section has no flutter point (it diverges statically at U* = "
                         f"{lin['divergence_speed']:.6g}); the time-domain search brackets a flutter speed: "
                         "use --method exact")
    out["divergence_speed"] = lin["divergence_speed"]
    say(f"time-domain flutter search ({study.master} coupling)")
    td = find_flutter_speed(params, dt=study.dt, k_dt=study.k_dt, periods=study.periods, bracket=study.bracket,
                            rtol=study.rtol, max_runs=study.max_runs, initial=BodyState(alpha=study.alpha0),
                            master=study.master, wake=_wake(study.merge_beyond, study.remove_beyond,
                                                            study.merge_tolerance),
                            springs=study.springs_tuple, solver_options=study.solver_options, progress=progress,
                            log=say)
    out.update(td.as_dict())
    out["jones"] = _linear(params, "jones")
    if study.plot_dir is not None:
        study.plot_dir.mkdir(parents=True, exist_ok=True)
        figures.append(str(plot_growth_rates(td, study.plot_dir / "growth_rate.png")))
        runs = _response_runs(study, td, progress, say)
        out["responses"] = [r.as_dict() for r in runs]
        figures.append(str(plot_responses(td, study.plot_dir / "responses.png", runs=runs)))
    if study.lesp_crit is not None:
        out["limit_cycles"] = _limit_cycles(study, td.flutter_speed, progress, say, figures)
    if figures:
        out["figures"] = figures
    return out


def _response_runs(study, td, progress, say):
    """Runs below and above the flutter speed found, for the response figure."""
    import time

    from .time_domain import SpeedEvaluation, coupled_run, growth_rate

    runs = []
    periods = study.response_periods or 2.0 * study.periods
    duration = periods * math.pi / td.linear.reduced_frequency
    for f in study.response_factors:
        u = f * td.flutter_speed
        t0 = time.perf_counter()
        hist, sec = coupled_run(study.params, u, dt=td.dt, duration=duration, initial=BodyState(alpha=study.alpha0),
                                master=study.master, wake=_wake(study.merge_beyond, study.remove_beyond,
                                                                study.merge_tolerance),
                                springs=study.springs_tuple, solver_options=study.solver_options, progress=progress,
                                description=f"response U* = {u:.5g}", stop_amplitude=20.0 * study.alpha0)
        g = growth_rate(hist, sec.omega_alpha, sec.semichord)
        say(f"response at U* = {u:.6g} ({f:g} U*_F): sigma/omega_alpha = {g.sigma:+.5f}")
        runs.append(SpeedEvaluation(u, g, len(hist), time.perf_counter() - t0, hist.mean_iterations, hist))
    return runs


def _limit_cycles(study, flutter_speed, progress, say, figures) -> list[dict]:
    from ..structure.section import speed_index_to_omega_alpha

    speeds = study.lco_speeds or [study.lco_factor * flutter_speed]
    results = []
    for u in speeds:
        omega_alpha = speed_index_to_omega_alpha(u)
        duration = study.lco_duration or study.lco_periods * 2.0 * math.pi / omega_alpha
        record = None
        if study.record is not None:
            record = study.record if len(speeds) == 1 else study.record.with_name(
                f"{study.record.stem}_U{u:.4g}{study.record.suffix}")
        say(f"limit cycle at U* = {u:.5g} ({u / flutter_speed:.3f} x the flutter speed), LESP_crit = "
            f"{study.lesp_crit}, alpha(0) = {math.degrees(study.lco_alpha0):.3g} deg, {duration:.4g} c/U")
        hist, lc, rec_path = run_limit_cycle(study.params, u, lesp_crit=study.lesp_crit, alpha0=study.lco_alpha0,
                                             duration=duration, dt=study.lco_dt, master=study.lco_master,
                                             springs=study.springs_tuple, solver_options=study.solver_options,
                                             merge_beyond=study.lco_merge_beyond,
                                             remove_beyond=study.lco_remove_beyond,
                                             merge_tolerance=study.merge_tolerance, record=record,
                                             snapshot_every=study.snapshot_every, progress=progress)
        d = lc.as_dict()
        d.update(flutter_speed_ratio=u / flutter_speed, levs_shed=int(np.nansum(hist["lev_shed"])),
                 mean_iterations=hist.mean_iterations, duration=duration, dt=study.lco_dt,
                 recording=str(rec_path) if rec_path else None)
        say(f"  pitch amplitude {d['alpha_amplitude_deg']:.3f} deg, heave amplitude {lc.h_amplitude:.4f} c, "
            f"omega/omega_alpha = {lc.frequency_ratio:.4f}, settled: {lc.settled} "
            f"(amplitude change {100 * lc.amplitude_change:+.2f} %)")
        results.append(d)
        if study.plot_dir is not None:
            study.plot_dir.mkdir(parents=True, exist_ok=True)
            figures.append(str(plot_limit_cycle(hist, lc, study.plot_dir / f"limit_cycle_U{u:.4g}.png",
                                                flutter_speed=flutter_speed)))
    return results


def run_limit_cycle(params: SectionParameters, speed_index: float, *, lesp_crit: float, alpha0: float,
                    duration: float, dt: float = 0.015, master: str = "implicit", springs=None,
                    solver_options: dict | None = None, merge_beyond: float | None = 6.0,
                    remove_beyond: float | None = 40.0, merge_tolerance: float = 1e-4, record: Path | None = None,
                    snapshot_every: int = 20, progress: bool = True, cycles: int = 6):
    """One coupled run with LEV shedding from α(0) = ``alpha0``; returns (history, LimitCycle, path).

    With ``record``, the accepted steps are recorded to that MCAP file with the
    :class:`~ldvm_cosim.recording.Recorder` (metadata: the section and the speed).
    """
    from .time_domain import coupled_run, limit_cycle

    wake = _wake(merge_beyond, remove_beyond, merge_tolerance)
    recorders = []

    def wrap(solver):
        from ..recording import Recorder

        record.parent.mkdir(parents=True, exist_ok=True)
        meta = {"study": "limit cycle", "speed_index": speed_index, "alpha0_deg": math.degrees(alpha0),
                "section": {k: v for k, v in params.__dict__.items()}, "master": master}
        rec = Recorder(solver, record, snapshot_every=snapshot_every, metadata=meta)
        recorders.append(rec)
        return rec

    try:
        hist, section = coupled_run(params, speed_index, dt=dt, duration=duration, initial=BodyState(alpha=alpha0),
                                    master=master, lesp_crit=lesp_crit, wake=wake, springs=springs,
                                    solver_options=solver_options, aero_wrapper=wrap if record else None,
                                    progress=progress, description=f"LCO U* = {speed_index:.4g}")
    finally:
        for rec in recorders:
            rec.close()
    lc = limit_cycle(hist, speed_index, section.chord, section.u_ref, cycles=cycles)
    return hist, lc, record


# --------------------------------------------------------------------------------------------------
# Output
# --------------------------------------------------------------------------------------------------


def history_from_recording(path):
    """The coupled history (:class:`~ldvm_cosim.coupling.CouplingHistory`) of a run recorded by
    :func:`run_limit_cycle` (MCAP), to re-plot it.

    The recording has every accepted step (motion and loads); the initial pitch comes from its
    ``run`` metadata (``alpha0_deg``), and the speed index is put in ``meta``.
    """
    from ..coupling.history import INFO_FIELDS, LOAD_FIELDS, MOTION_FIELDS, CouplingHistory
    from ..recording import read_recording

    run = read_recording(path)
    steps = run.steps
    cols = {"t": np.asarray(steps["t"], dtype=float)}
    for name in (*MOTION_FIELDS, *LOAD_FIELDS):
        cols[name] = np.asarray(steps[name], dtype=float) if name in steps.keys() else np.full(cols["t"].size, np.nan)
    for name in INFO_FIELDS:
        cols[name] = np.full(cols["t"].size, np.nan)
    meta = run.metadata.get("run", {})
    alpha0 = math.radians(float(meta.get("alpha0_deg", 0.0)))
    dt = float(steps["dt"][0]) if cols["t"].size else 0.0
    hist = CouplingHistory(cols, BodyState(alpha=alpha0), str(meta.get("master", "recorded")), dt, 0.0)
    config = run.metadata.get("config", {})
    if "lesp_crit" in config and config["lesp_crit"] != "null":
        hist.meta["lesp_crit"] = float(config["lesp_crit"])
    if "speed_index" in meta:
        hist.meta["speed_index"] = float(meta["speed_index"])
    return hist


def format_report(result: dict) -> str:
    """A short human-readable summary of :func:`run_study`'s result."""
    lines = []
    s = result["section"]
    flap = "" if s.get("c") is None else (f", flap c = {s['c']:g}, x_beta = {s['x_beta']:g}, r_beta^2 = "
                                          f"{s['r_beta2']:g}, omega_beta = {s['omega_beta']:g}")
    lines.append(f"section: mu = {s['mu']:g}, a = {s['a']:g}, x_alpha = {s['x_alpha']:g}, r_alpha^2 = "
                 f"{s['r_alpha2']:g}, omega_h = {s['omega_h']:g}{flap}")
    lines.append(f"{'method':<28}{'U*_F = U/(b w_a)':>18}{'k = wb/U':>12}{'w/w_a':>10}")

    def row(name, d, extra=""):
        if d["flutter_speed"] is None:
            lines.append(f"{name:<28}{'no flutter':>18}")
            return
        lines.append(f"{name:<28}{d['flutter_speed']:>18.5f}{d['reduced_frequency']:>12.5f}"
                     f"{d['frequency_ratio']:>10.5f}{extra}")

    if result["method"] == "time-domain":
        row("exact (Theodorsen)", result["linear"])
        row("Jones state space", result["jones"])
        row(f"time domain ({result['master']})", result,
            f"   {100 * result['relative_difference']:+.2f} % vs exact")
        lines.append(f"  aerofoil step dt = {result['dt']:.5g} c/U, runs of {result['duration']:.4g} c/U, "
                     f"{len(result['evaluations'])} runs{'' if result['converged'] else ' (bracket not converged)'}")
        for e in result["evaluations"]:
            lines.append(f"    U* = {e['speed_index']:.5f}: sigma/w_a = {e['sigma']:+.5f} "
                         f"(log decrement {e['log_decrement_sigma']:+.5f}), w/w_a = {e['frequency_ratio']:.4f}")
    else:
        row("exact (Theodorsen)" if result["method"] == "exact" else "Jones state space", result)
    u_div = result.get("divergence_speed")
    if u_div is not None:
        first = result.get("instability")
        note = " (before flutter: the section diverges first)" if first == "divergence" else ""
        lines.append(f"static divergence at U*_D = {u_div:.5f}{note}")
    for lc in result.get("limit_cycles", []):
        lines.append(f"limit cycle at U* = {lc['speed_index']:.5g} ({lc['flutter_speed_ratio']:.3f} U*_F): pitch "
                     f"amplitude {lc['alpha_amplitude_deg']:.3f} deg, heave amplitude {lc['h_amplitude']:.4f} c, "
                     f"w/w_a = {lc['frequency_ratio']:.4f}, k = {lc['reduced_frequency']:.4f}, "
                     f"{'settled' if lc['settled'] else 'NOT settled'} "
                     f"(amplitude change {100 * lc['amplitude_change']:+.2f} % over the last {lc['cycles']} cycles), "
                     f"{lc['levs_shed']} LEVs shed")
        if lc.get("recording"):
            lines.append(f"  recording: {lc['recording']}")
    for f in result.get("figures", []):
        lines.append(f"figure: {f}")
    return "\n".join(lines)


# --------------------------------------------------------------------------------------------------
# Figures (matplotlib, Agg backend; each function writes one PNG and returns its path)
# --------------------------------------------------------------------------------------------------


def _pyplot():
    import matplotlib

    matplotlib.use("Agg", force=False)
    import matplotlib.pyplot as plt

    return plt


def plot_growth_rates(td, path: Path) -> Path:
    """σ/ω_α of every time-domain run against U*, next to the Jones state space's least stable
    eigenvalue (linear theory), with the exact and the time-domain flutter speeds."""
    from .linear import jones_state_matrix

    plt = _pyplot()
    ev = sorted(td.evaluations, key=lambda e: e.speed_index)
    u = np.array([e.speed_index for e in ev])
    sig = np.array([e.growth.sigma for e in ev])
    ld = np.array([e.growth.log_decrement_sigma for e in ev])
    lin = td.linear
    lo, hi = min(u.min(), lin.flutter_speed) * 0.97, max(u.max(), lin.flutter_speed) * 1.03
    grid = np.linspace(lo, hi, 120)
    def least_stable(s):
        lam = np.linalg.eigvals(jones_state_matrix(td.params, s))
        lam = lam[np.abs(lam.imag) > 1e-6]
        return float(np.max(lam.real)) if lam.size else np.nan

    jones = np.array([least_stable(s) for s in grid])
    fig, ax = plt.subplots(figsize=(7, 4.2))
    ax.axhline(0.0, color="0.6", lw=0.8)
    if np.any(np.isfinite(jones)):
        ax.plot(grid, jones, "-", color="C0", lw=1.2, label="linear, Jones state space (least stable mode)")
    ax.plot(u, sig, "o", color="C3", label="LDVM + section, matrix-pencil fit")
    # the axes cover the fitted growth rates and the linear curve; a log decrement far outside them
    # (beating of two close modes, where one peak fit means nothing) is drawn at the edge
    ref = np.concatenate([sig, jones[np.isfinite(jones)]])
    span = max(float(np.ptp(ref)), 1e-4)
    lo_y, hi_y = float(ref.min()) - 0.1 * span, float(ref.max()) + 0.1 * span
    outside = (ld < lo_y) | (ld > hi_y)
    if np.any(~outside):
        ax.plot(u[~outside], ld[~outside], "x", color="k", ms=6, label="LDVM + section, log decrement of pitch")
    if np.any(outside):
        ax.plot(u[outside], np.clip(ld[outside], lo_y, hi_y), "^" if np.all(ld[outside] > hi_y) else "v",
                color="0.4", ms=5, label=f"log decrement off the axes ({int(outside.sum())} runs: modes beat)")
    ax.set_ylim(lo_y, hi_y)
    ax.axvline(lin.flutter_speed, color="C0", ls="--", lw=1,
               label=f"exact Theodorsen $U^*_F$ = {lin.flutter_speed:.4f}")
    ax.axvline(td.flutter_speed, color="C3", ls=":", lw=1.2, label=f"time domain $U^*_F$ = {td.flutter_speed:.4f}")
    ax.set_xlabel(r"$U^* = U/(b\omega_\alpha)$")
    ax.set_ylabel(r"growth rate $\sigma/\omega_\alpha$")
    ax.set_title(f"Growth rate of a small perturbation ({td.master} coupling, dt = {td.dt:.4g} c/U)", fontsize=10)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=130)
    plt.close(fig)
    return path


def plot_responses(td, path: Path, runs=None) -> Path:
    """Pitch, heave (and flap) responses below and above the flutter speed: ``runs`` (evaluations
    with histories), or by default the lowest stable and the highest unstable runs of the search;
    dashed, the envelope e^{σt} of the fitted growth rate."""
    plt = _pyplot()
    if runs is None:
        stable = [e for e in td.evaluations if e.growth.sigma < 0 and e.history is not None]
        unstable = [e for e in td.evaluations if e.growth.sigma >= 0 and e.history is not None]
        runs = ([min(stable, key=lambda e: e.speed_index)] if stable else []) + \
               ([max(unstable, key=lambda e: e.speed_index)] if unstable else [])
    picks = sorted(runs, key=lambda e: e.speed_index)
    has_flap = any(np.any(e.history["beta"] != 0) for e in picks)
    rows = 3 if has_flap else 2
    fig, axes = plt.subplots(rows, len(picks), figsize=(5.2 * len(picks), 2.1 * rows + 0.6), sharex="col",
                             squeeze=False)
    for j, e in enumerate(picks):
        h = e.history
        t = h.with_initial("t")
        u_ratio = e.speed_index / td.flutter_speed
        kind = "stable" if e.growth.sigma < 0 else "unstable"
        axes[0, j].set_title(f"U* = {e.speed_index:.4f} ({u_ratio:.3f} U*_F, {kind}): "
                             f"σ/ω_α = {e.growth.sigma:+.4f}", fontsize=9)
        alpha = np.degrees(h.with_initial("alpha"))
        axes[0, j].plot(t, alpha, lw=0.9)
        rate = e.growth.sigma * h.meta.get("omega_alpha", 2.0 / e.speed_index)
        last = t >= t[-1] - 2.0 * math.pi / max(e.growth.frequency * h.meta.get("omega_alpha", 1.0), 1e-9)
        amp = float(np.max(np.abs(alpha[last])))
        env = amp * np.exp(rate * (t - t[-1]))
        fit_from = t[0] + 0.25 * (t[-1] - t[0])
        m = t >= fit_from
        axes[0, j].plot(t[m], env[m], "k--", lw=0.7)
        axes[0, j].plot(t[m], -env[m], "k--", lw=0.7)
        axes[0, j].set_ylabel("α [deg]")
        axes[1, j].plot(t, h.with_initial("h") / 0.5, lw=0.9, color="C1")
        axes[1, j].set_ylabel("h/b (up)")
        if has_flap:
            axes[2, j].plot(t, np.degrees(h.with_initial("beta")), lw=0.9, color="C2")
            axes[2, j].set_ylabel("β [deg]")
        axes[-1, j].set_xlabel("t [c/U]")
        for ax in axes[:, j]:
            ax.grid(alpha=0.3)
    fig.suptitle(f"Coupled LDVM + typical section ({td.master} coupling), α(0) = "
                 f"{math.degrees(picks[0].history.initial.alpha):.2g}°, LESP off; dashed: e^(σt) of the fit "
                 f"(from {0.25:.0%} of the run)", fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=130)
    plt.close(fig)
    return path


def plot_limit_cycle(hist, lc, path: Path, flutter_speed: float | None = None, lesp_crit: float | None = None) -> Path:
    """The run to the limit cycle: pitch and heave histories, the pitch amplitude per cycle, the
    phase portrait and the LESP over the last cycles."""
    plt = _pyplot()
    t = hist["t"]
    a = np.degrees(hist["alpha"])
    fig, axes = plt.subplots(2, 2, figsize=(11, 6.5))
    ax = axes[0, 0]
    ax.plot(hist.with_initial("t"), np.degrees(hist.with_initial("alpha")), lw=0.4)
    ax.set_xlabel("t [c/U]")
    ax.set_ylabel("α [deg]")
    ratio = f" ({lc.speed_index / flutter_speed:.3f} × U*_F = {flutter_speed:.4g})" if flutter_speed else ""
    ax.set_title(f"U* = {lc.speed_index:.4g}{ratio}: pitch; heave amplitude {lc.h_amplitude:.4f} c", fontsize=9)
    ax = axes[0, 1]
    d = hist["alpha"] - lc.alpha_mean
    up = np.nonzero((d[:-1] < 0) & (d[1:] >= 0))[0]
    amps, times = [], []
    for i0, i1 in zip(up[:-1], up[1:], strict=True):
        seg = a[i0:i1 + 1]
        amps.append(0.5 * (seg.max() - seg.min()))
        times.append(t[i1])
    ax.plot(times, amps, ".-", ms=3)
    ax.axhline(math.degrees(lc.alpha_amplitude), color="C3", ls="--", lw=0.8,
               label=f"limit cycle: {math.degrees(lc.alpha_amplitude):.2f}°")
    ax.set_xlabel("t [c/U]")
    ax.set_ylabel("pitch amplitude per cycle [deg]")
    ax.set_title(f"settling ({'settled' if lc.settled else 'not settled'}: "
                 f"{100 * lc.amplitude_change:+.2f} % over the last {lc.cycles} cycles)", fontsize=9)
    ax.legend(fontsize=8)
    last = t >= t[-1] - lc.cycles * lc.period
    ax = axes[1, 0]
    ax.plot(a[last], np.degrees(hist["alpha_dot"][last]), lw=0.7)
    ax.set_xlabel("α [deg]")
    ax.set_ylabel("dα/dt [deg per c/U]")
    ax.set_title(f"phase portrait, last {lc.cycles} cycles: ω/ω_α = {lc.frequency_ratio:.4f}, "
                 f"k = {lc.reduced_frequency:.4f}", fontsize=9)
    ax = axes[1, 1]
    ax.plot(t[last], hist["lesp"][last], lw=0.7, label="LESP = A0")
    if lesp_crit is None:
        lesp_crit = hist.meta.get("lesp_crit")
    if lesp_crit:
        for sgn in (1, -1):
            ax.axhline(sgn * lesp_crit, color="C3", ls="--", lw=0.8)
    shed = hist["lev_shed"][last] > 0
    ax.plot(t[last][shed], hist["lesp"][last][shed], ".", ms=2, color="C3", label="LEV shed")
    ax.set_xlabel("t [c/U]")
    ax.set_ylabel("LESP")
    ax.legend(fontsize=8, loc="upper right")
    ax.set_title("leading-edge suction parameter, last cycles", fontsize=9)
    for axx in axes.flat:
        axx.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=130)
    plt.close(fig)
    return path
