"""Run one sweep point: build its case, simulate it, average the cycles, return one table row.

This is the function that the local process pool and the dask workers call
(:func:`evaluate_point`); it takes the point's resolved case (nested sections, plain data) so that it
pickles cheaply and needs nothing but an installed ``ldvm_cosim`` on the worker. A failure inside a
run (a solver error) is returned as a row with ``status = "error"`` and the message, so that one bad
point does not stop a sweep; bad keys and values are caught earlier, when the sweep file is read.

Row columns (a tidy table: one run per row):

* ``key`` — the point's hash (:func:`ldvm_cosim.sweep.spec.case_key`); ``status``, ``error``;
* every scalar of the resolved case as ``section.name`` (``motion.strouhal``, ``solver.lesp_crit``;
  a key left unset is absent, i.e. empty/NaN in the table: for ``solver.lesp_crit`` that means no LEV),
  and ``case``, the whole resolved case as JSON (to rebuild or re-run the point exactly);
* ``period``, ``dt``, ``n_steps`` [time units, steps]; for harmonic motions ``omega`` [rad/time],
  ``k`` (ωc/2U), ``alpha_amp_deg``, ``h_amp``, ``beta_amp_deg`` (the resolved amplitudes: for the
  Anderson kinematics ``alpha_amp_deg`` is the pitch amplitude θ0 of the chosen reading);
* the propulsion over the chosen cycles (:mod:`ldvm_cosim.studies.cycles`): ``ct``, ``cp``, ``eta``,
  ``cp_heave``, ``cp_pitch``, ``cp_flap``, ``first_cycle``, ``last_cycle``, ``n_cycles``,
  ``cycle_change``, ``cycle_spread``, ``periodic``; ``ct_stderr``, ``cp_stderr``, ``eta_stderr``,
  the standard errors of the three means over the averaged cycles, serial correlation included
  (:func:`ldvm_cosim.analysis.mean_stderr`; NaN with fewer than 4 averaged cycles);
* with ``[run] replicas = N``: one row for the N replicas of the point (:mod:`.replicas`): the
  means over the replicas, ``ct_spread``, ``cp_spread``, ``eta_spread`` (their standard deviation),
  ``ct_stderr`` etc. then the standard error of the replica mean, ``ct_cycle_stderr`` etc. the mean
  of the runs' cycle standard errors, and ``n_replicas``;
* for a flexible foil (a ``[structure]`` section, :mod:`ldvm_cosim.flexible`): ``cp_modes`` (the
  flexure's share of ``cp``), ``stiffness_S``, ``mass_ratio_R``, ``frequency_ratio``, ``tip_amp``,
  ``tip_phase_deg``, ``cp_dissipated``, ``iterations``, ``unconverged_steps``, ``energy_residual``
  (:func:`ldvm_cosim.flexible.flexible_row`) and ``structure_code`` (the hash of the plate's and the
  coupling's sources, :func:`structure_code_hash`); with replicas the statistics are combined like
  the aerodynamic means (the means, a circular mean of the phase, ``tip_amp_spread``,
  ``tip_amp_stderr`` etc., the worst ``unconverged_steps`` and ``energy_residual``) and the plate's
  parameters and ``structure_code`` are replica 0's (:mod:`.replicas`);
* ``n_tev``, ``n_lev`` (free vortices at the end), ``lev_steps`` (fraction of steps that shed an
  LEV), ``max_abs_cl``, ``max_abs_cd`` over the averaged cycles, ``load_spike`` (max |Cl| over the
  median |Cl| there: about 1.4 for a harmonic Cl, a few with LEV bursts; above ``SPIKE_LIMIT`` the
  run had a singular step and its means are not to be trusted);
* ``wall_s`` (simulation), ``cpu_s`` (this process's CPU time for the point: on a shared machine the
  honest measure of cost), ``steps_per_s``, ``version``, ``worker`` (host:pid), ``threads`` (numba
  threads the run could use: 1 in a sweep), ``code`` (hash of the solver's sources,
  :func:`solver_code_hash`), ``t_start``, ``t_end`` (Unix time [s]: the span of a
  sweep's rows is its wall time).
"""

from __future__ import annotations

import json
import math
import os
import socket
import time

import numpy as np

from .build import build_case
from .spec import case_key

__all__ = ["evaluate_point", "RESULT_COLUMNS", "SPIKE_LIMIT"]

RESULT_COLUMNS = ("ct", "cp", "eta", "cp_heave", "cp_pitch", "cp_flap")
SPIKE_LIMIT = 20.0


def _flat_scalars(case: dict, prefix: str = "") -> dict:
    """The scalars of a nested case as ``section.name`` columns (lists as their text)."""
    out = {}
    for k, v in case.items():
        if isinstance(v, dict):
            out.update(_flat_scalars(v, f"{prefix}{k}."))
        elif isinstance(v, list):
            out[f"{prefix}{k}"] = str(v)
        else:
            out[f"{prefix}{k}"] = v
    return out


# The code that decides a run's numbers: the solver core (every module of ``aero/``), the motions,
# the driver, the cycle analysis that picks the averaged cycles, and the replicas' perturbation and
# combination (tests/test_sweep_results.py checks that this covers everything the solver imports).
_DRIVER_SOURCES = ("motion.py", "simulate.py", "timeseries.py", "analysis.py", "studies/cycles.py",
                   "sweep/replicas.py")
_code_hash = None


def solver_sources() -> list[str]:
    """The files (relative to the package folder) whose code decides a run's numbers.

    Returns
    -------
    list of str
        Every module of ``aero/`` and the driver sources (motions, driver, cycle analysis, replicas).
    """
    from pathlib import Path

    root = Path(__file__).resolve().parent.parent
    core = sorted(p.relative_to(root).as_posix() for p in (root / "aero").glob("*.py"))
    return [*core, *_DRIVER_SOURCES]


def solver_code_hash() -> str:
    """Hash (12 hex digits) of the solver's source files.

    Rows with different values came from different solver code (a resumed sweep may mix them; the
    reports say so). Computed once per process.

    Returns
    -------
    str
        The first 12 hex digits of the SHA-256 of the names and contents of :func:`solver_sources`.
    """
    global _code_hash
    if _code_hash is None:
        import hashlib
        from pathlib import Path

        root = Path(__file__).resolve().parent.parent
        h = hashlib.sha256()
        for name in solver_sources():
            f = root / name
            if f.exists():
                h.update(name.encode() + b"\0" + f.read_bytes())
        _code_hash = h.hexdigest()[:12]
    return _code_hash


# The code that decides a flexible foil's numbers besides the solver's: the case section, the plate
# and the coupling masters (the rows of a [structure] case carry their hash as ``structure_code``).
_STRUCTURE_SOURCES = ("flexible.py", "structure/plate.py", "coupling/components.py", "coupling/implicit.py",
                      "coupling/explicit.py", "coupling/history.py", "coupling/predictors.py",
                      "coupling/relaxation.py")
_structure_hash = None


def structure_code_hash() -> str:
    """Hash (12 hex digits) of the flexible foil's sources (:data:`_STRUCTURE_SOURCES`), computed once."""
    global _structure_hash
    if _structure_hash is None:
        import hashlib
        from pathlib import Path

        root = Path(__file__).resolve().parent.parent
        h = hashlib.sha256()
        for name in _STRUCTURE_SOURCES:
            h.update(name.encode() + b"\0" + (root / name).read_bytes())
        _structure_hash = h.hexdigest()[:12]
    return _structure_hash


def _single_thread(threads: int | None) -> int:
    """Keep numba to ``threads`` threads in this worker (two parallel runs on 2 cores slow each other).

    Returns the number of threads numba's parallel kernels will use.
    """
    import numba

    if threads is not None:
        numba.set_num_threads(max(1, min(threads, numba.config.NUMBA_NUM_THREADS)))
    return int(numba.get_num_threads())


def evaluate_point(case: dict, threads: int | None = 1) -> dict:
    """Simulate one resolved case and return its results row.

    The columns are those of the module docstring. A case with ``[run] replicas`` runs its replicas
    here, one after the other, into one row (:mod:`.replicas`). A failure inside the run is returned as
    a row with ``status = "error"`` and the message, so that one bad point does not stop a sweep.

    Parameters
    ----------
    case : dict
        The point's resolved case (nested sections, plain data).
    threads : int or None, optional
        numba threads for the run (None leaves numba's setting).

    Returns
    -------
    dict
        The results row.
    """
    if case.get("run", {}).get("replicas") is not None:
        from .replicas import evaluate_replicated

        return evaluate_replicated(case, threads)
    from .. import __version__
    from ..simulate import simulate
    from ..studies.cycles import periodic_analysis

    n_threads = _single_thread(threads)
    row = {"key": case_key(case), "status": "ok", "error": ""}
    row.update(_flat_scalars(case))
    row["case"] = json.dumps(case, sort_keys=True)
    row.update({"version": __version__, "worker": f"{socket.gethostname()}:{os.getpid()}", "threads": n_threads,
                "code": solver_code_hash()})
    t0, c0 = time.perf_counter(), time.process_time()
    row["t_start"] = time.time()
    try:
        parsed, options = build_case(case)
        cfg, motion = parsed.config, parsed.motion
        row.update(period=parsed.period, dt=cfg.dt, n_steps=parsed.n_steps)
        omega = getattr(motion, "omega", None)
        if omega is not None:
            row.update(omega=omega, k=omega * cfg.chord / (2.0 * cfg.u_ref),
                       alpha_amp_deg=math.degrees(getattr(motion, "alpha_amp", 0.0)),
                       h_amp=getattr(motion, "h_amp", 0.0),
                       beta_amp_deg=math.degrees(getattr(motion, "beta_amp", 0.0)))
        if parsed.structure is None:
            hist = simulate(cfg, motion, n_steps=parsed.n_steps)
        else:
            from ..flexible import run_flexible

            hist = run_flexible(cfg, motion, parsed.structure, parsed.n_steps)
        wall = time.perf_counter() - t0
        pa = periodic_analysis(hist, parsed.period, skip=options["skip"], tol=options["tol"],
                               cycles=options["cycles"], chord=cfg.chord, u_ref=cfg.u_ref)
        row.update(pa.as_row())
        if parsed.structure is not None:
            from ..flexible import flexible_row

            row["cp_modes"] = pa.analysis.cp_modes
            row.update(flexible_row(hist, parsed.structure, cfg, parsed.period, pa.cycles))
            row["structure_code"] = structure_code_hash()
        t = np.asarray(hist["t"])
        first, last = pa.cycles
        window = (t > (first - 1) * parsed.period + 1e-9) & (t <= last * parsed.period + 1e-9)
        cl = np.abs(np.asarray(hist["cl"])[window])
        row.update(n_tev=int(hist["n_tev"][-1]), n_lev=int(hist["n_lev"][-1]),
                   lev_steps=float(np.mean(np.asarray(hist["lev_shed"], dtype=float))),
                   max_abs_cl=float(np.max(cl)),
                   max_abs_cd=float(np.max(np.abs(np.asarray(hist["cd"])[window]))),
                   load_spike=float(np.max(cl) / max(float(np.median(cl)), 1e-12)),
                   wall_s=wall, cpu_s=time.process_time() - c0,
                   steps_per_s=parsed.n_steps / wall if wall > 0 else math.inf)
    except Exception as exc:  # one failed run must not stop the sweep: report it in its row
        row.update(status="error", error=f"{type(exc).__name__}: {exc}", wall_s=time.perf_counter() - t0)
    row["t_end"] = time.time()
    return row
