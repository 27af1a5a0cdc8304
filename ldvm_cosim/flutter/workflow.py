"""Running a flutter study: the work behind ``ldvm-cosim flutter``.

A :class:`~.study.FlutterStudy` in, a plain JSON-able dict out, with at least ``flutter_speed``
(U* = U/(bω_α)), ``reduced_frequency`` (k = ωb/U) and ``frequency_ratio`` (ω/ω_α). The methods:

* ``exact`` — Theodorsen's theory (k-method / flutter determinant), :func:`~.linear.flutter_exact`;
* ``jones`` — Jones' approximation of Wagner's function as a state space, :func:`~.linear.flutter_jones`;
* ``time-domain`` — the coupled LDVM + typical-section simulation, :func:`~.time_domain.find_flutter_speed`,
  reported next to the exact prediction; with ``lesp_crit`` set, runs above the flutter speed with
  LEV shedding on, started from a large perturbation, and their limit cycles
  (:func:`~.time_domain.limit_cycle`), optionally recorded to MCAP.

The case files are read by :mod:`.cases`, the result is summarised by :mod:`.report` and drawn by
:mod:`.plots`.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from ..aero.config import WakeManagement
from ..aero.state import BodyState
from ..structure.parameters import SectionParameters
from .plots import plot_growth_rates, plot_limit_cycle, plot_responses
from .study import FlutterStudy

__all__ = ["run_study", "run_limit_cycle"]


def _linear(params, method):
    """Flutter by the linear ``method`` ("exact" or "jones"), with the static divergence speed.

    The result dict also says which of the two instabilities comes first (``instability``:
    "flutter" or "divergence"); with no dynamic instability in range but a divergence speed, the
    flutter entries are None.
    """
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
    """The far-wake management of a run, or None when neither distance is given (every vortex kept)."""
    if merge_beyond is None and remove_beyond is None:
        return None
    return WakeManagement(remove_beyond=remove_beyond, merge_beyond=merge_beyond, merge_tolerance=tol)


def run_study(study: FlutterStudy, progress: bool = True, log=None) -> dict:
    """Run ``study``; returns the JSON-able result (see the module docstring).

    Parameters
    ----------
    study : FlutterStudy
        The study (validated here).
    progress : bool, optional
        Progress bars for the coupled runs.
    log : callable, optional
        Called with a line of text per step of the work.

    Returns
    -------
    dict
        The result: the section, the method, ``flutter_speed`` (U* = U/(bω_α)), ``reduced_frequency``
        (k = ωb/U), ``frequency_ratio`` (ω/ω_α), ``divergence_speed``; for the time domain also the
        runs, the exact and Jones points and the responses; ``limit_cycles`` with ``lesp_crit``;
        ``figures`` when drawn.

    Raises
    ------
    ValueError
        If the study is invalid, or the time-domain method is asked of a section with no flutter point
        (it diverges statically).
    """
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
    """The limit-cycle runs of ``study`` (LEV shedding on, above ``flutter_speed``), one result dict each.

    Their figures' paths are appended to ``figures`` when the study has a plot directory.
    """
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
    """One coupled run with LEV shedding from α(0) = ``alpha0``, and its limit cycle.

    With ``record``, the accepted steps are recorded to that MCAP file with the
    :class:`~ldvm_cosim.recording.Recorder` (metadata: the section and the speed).

    Parameters
    ----------
    params : SectionParameters
        The section.
    speed_index : float
        U* = U/(bω_α).
    lesp_crit : float
        The critical LESP.
    alpha0 : float
        The initial pitch [rad].
    duration, dt : float
        Run length and step [time unit].
    master : str, optional
        "implicit" or "explicit".
    springs : tuple of Spring, optional
        Nonlinear springs per degree of freedom.
    solver_options : dict, optional
        :class:`~ldvm_cosim.aero.config.SolverConfig` options.
    merge_beyond, remove_beyond : float, optional
        Far-wake management [chords]; both None: every vortex kept.
    merge_tolerance : float, optional
        Far-wake management.
    record : Path, optional
        The MCAP file to record to.
    snapshot_every : int, optional
        A wake snapshot every that many steps.
    progress : bool, optional
        A progress bar.
    cycles : int, optional
        The pitch cycles analysed (:func:`~.time_domain.limit_cycle`).

    Returns
    -------
    tuple
        (history, :class:`~.time_domain.LimitCycle`, ``record``).
    """
    from .time_domain import coupled_run, limit_cycle

    wake = _wake(merge_beyond, remove_beyond, merge_tolerance)
    recorders = []

    def wrap(solver):
        """A :class:`~ldvm_cosim.recording.Recorder` around ``solver`` writing to ``record``.

        Closed by the caller.
        """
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
