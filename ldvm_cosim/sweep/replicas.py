"""Replicas: each sweep point run N times with tiny distinct perturbations, combined into one row.

With leading-edge shedding the flow amplifies round-off, so one run is one sample and its cycle
means scatter from run to run. ``[run] replicas = N`` in a sweep file (or as a swept key,
``run.replicas = [1, 8]``) runs every point N times:

* replica k (k = 0..N−1) is the point's case with the pitch amplitude raised by k·ε radians,
  ε = ``[run] perturbation`` (default 1e-9 rad): ``motion.alpha0`` for the Anderson kinematics (the
  maximum angle of attack or the pitch amplitude, by the reading; through the max-AoA reading θ0
  moves by −k·ε), ``motion.alpha_amp`` for a harmonic motion; a ``_deg`` key is raised by the same
  angle in degrees. Replica 0 is the point's case itself (without the replicas keys), bit for bit.
  The perturbation is written into each replica's case (:func:`replica_cases`), and the point's
  case (the row's ``case`` column, with ``run.replicas`` and ``run.perturbation``) determines
  the replicas, so a row is reproducible from its case alone;
* the replica runs are ordinary sweep runs, through the same runner (local processes or dask), one
  task each (:func:`run_cases`);
* they are combined into one row (:func:`combine_replicas`) keyed by the point's case:

  - ``ct``, ``cp``, ``eta``, ``cp_heave``, ``cp_pitch``, ``cp_flap``, ``n_tev``, ``n_lev``,
    ``lev_steps``: the means over the replicas (``eta`` the mean of the replicas' η);
  - ``ct_spread``, ``cp_spread``, ``eta_spread``: the standard deviation over the replicas
    (N − 1 degrees of freedom; NaN for N = 1);
  - ``ct_stderr``, ``cp_stderr``, ``eta_stderr``: the standard error of the replica mean,
    spread / √N (in a row without replicas these are the standard errors over the cycles of the
    one run);
  - ``ct_cycle_stderr``, ``cp_cycle_stderr``, ``eta_cycle_stderr``: the mean over the replicas of
    each run's standard error over its cycles; ``n_replicas``;
  - ``cycle_change``, ``cycle_spread``, ``max_abs_cl``, ``max_abs_cd``, ``load_spike``: the largest
    over the replicas; ``periodic``: all replicas periodic; ``wall_s``, ``cpu_s``: the sums;
  - a flexible plate's columns (a ``[structure]`` case, :func:`ldvm_cosim.flexible.flexible_row`):
    ``cp_modes``, ``tip_amp``, ``cp_dissipated`` and ``iterations`` the means over the replicas,
    ``tip_phase_deg`` their circular mean (in (−180°, 180°]); ``cp_modes``, ``tip_amp``,
    ``tip_phase_deg`` and ``cp_dissipated`` with ``_spread`` (standard deviation over the replicas,
    of the phase: of its differences from the circular mean) and ``_stderr`` (spread / √N) columns,
    as ``ct``; ``unconverged_steps`` the largest, ``energy_residual`` the largest in magnitude (with
    its sign); the plate's parameters ``stiffness_S``, ``mass_ratio_R``, ``frequency_ratio`` and
    ``structure_code`` (the same for every replica: the perturbation moves only the pitch
    amplitude) from replica 0;
  - the rest (time step, amplitudes, averaged cycles, code) from replica 0, the unperturbed run.

  A replica that fails makes the point's row an error row naming the replica.

A point without ``replicas`` runs once, unperturbed, and its row is what it always was (plus the
cycle standard errors).
"""

from __future__ import annotations

import copy
import json
import math

import numpy as np

from .build import PERTURBED_PARAMETER, _replica_options
from .spec import case_key

__all__ = ["replica_count", "replica_cases", "combine_replicas", "run_cases", "SPREAD_COLUMNS"]

_MEAN = ("ct", "cp", "eta", "cp_heave", "cp_pitch", "cp_flap", "n_tev", "n_lev", "lev_steps",
         "cp_modes", "tip_amp", "cp_dissipated", "iterations")
_MAX = ("cycle_change", "cycle_spread", "max_abs_cl", "max_abs_cd", "load_spike", "unconverged_steps")
_SUM = ("wall_s", "cpu_s")
_SPREAD = ("ct", "cp", "eta")
#: A flexible plate's statistics that get ``_spread`` and ``_stderr`` columns (written after the last
#: of them); ``tip_phase_deg`` is an angle [deg].
_PLATE_SPREAD = ("cp_modes", "tip_amp", "tip_phase_deg", "cp_dissipated")
_ANGLE_DEG = ("tip_phase_deg",)
_LARGEST_MAGNITUDE = ("energy_residual",)
SPREAD_COLUMNS = ("n_replicas", *(f"{q}_spread" for q in _SPREAD), *(f"{q}_cycle_stderr" for q in _SPREAD))


def replica_count(case: dict) -> int | None:
    """The point's ``[run] replicas`` (None: an ordinary single run).

    Parameters
    ----------
    case : dict
        The point's resolved case.

    Returns
    -------
    int or None
        The number of replicas, or None.
    """
    return case.get("run", {}).get("replicas")


def replica_cases(case: dict) -> list[dict]:
    """The resolved cases of the point's replicas (see the module docstring).

    Parameters
    ----------
    case : dict
        The point's resolved case, with ``[run] replicas`` (and optionally ``perturbation``).

    Returns
    -------
    list of dict
        N plain cases (no replicas keys): replica k with the pitch amplitude raised by k·ε rad (a
        ``_deg`` key by the same angle in degrees).

    Raises
    ------
    ValueError
        If the case has no ``[run] replicas``, or its replicas options are bad.
    """
    run = case.get("run", {})
    opts = _replica_options(run.get("replicas"), run.get("perturbation"), case.get("motion", {}))
    if opts["replicas"] is None:
        raise ValueError("replica_cases: the case has no [run] replicas")
    base = copy.deepcopy(case)
    base["run"].pop("replicas", None)
    base["run"].pop("perturbation", None)
    name = PERTURBED_PARAMETER[base["motion"]["kind"]]
    out = []
    for k in range(opts["replicas"]):
        c = copy.deepcopy(base)
        if k:
            m = c["motion"]
            delta = k * opts["perturbation"]
            if f"{name}_deg" in m:
                m[f"{name}_deg"] = float(m[f"{name}_deg"]) + math.degrees(delta)
            else:
                m[name] = float(m.get(name, 0.0)) + delta
        out.append(c)
    return out


def _values(rows: list[dict], name: str) -> np.ndarray:
    """The column ``name`` of ``rows`` as a float array (NaN where missing)."""
    return np.array([math.nan if r.get(name) is None else float(r[name]) for r in rows], dtype=float)


def combine_replicas(case: dict, rows: list[dict]) -> dict:
    """One results row from the rows of the point's replicas (in replica order).

    Parameters
    ----------
    case : dict
        The point's resolved case (with ``[run] replicas``).
    rows : list of dict
        The rows of :func:`ldvm_cosim.sweep.evaluate.evaluate_point` for :func:`replica_cases`.

    Returns
    -------
    dict
        The point's row (columns in the module docstring), keyed by the point's case.
    """
    from .evaluate import _flat_scalars

    n = len(rows)
    out = {"key": case_key(case), "status": "ok", "error": ""}
    out.update(_flat_scalars(case))
    out["case"] = json.dumps(case, sort_keys=True)
    bad = [(k, r) for k, r in enumerate(rows) if r.get("status") != "ok"]
    first = rows[0]
    if bad:
        k, r = bad[0]
        out.update(status="error", error=f"replica {k} of {n}: {r.get('error', '')}")
        for name in ("version", "worker", "threads", "code"):
            out[name] = first.get(name)
        out.update(wall_s=float(np.nansum(_values(rows, "wall_s"))), n_replicas=n)
        return out
    plate = [name for name in first if name in _PLATE_SPREAD]
    for name, value in first.items():
        if name in out or name.startswith(("solver.", "motion.", "run.", "analysis.")):
            continue
        if name in _MEAN:
            value = float(np.mean(_values(rows, name)))
        elif name in _ANGLE_DEG:
            value = _circular_mean_deg(_values(rows, name))
        elif name in _LARGEST_MAGNITUDE:
            v = _values(rows, name)
            value = float(v[np.argmax(np.abs(v))])
        elif name in _MAX:
            value = float(np.max(_values(rows, name)))
            if isinstance(first[name], int) and not isinstance(first[name], bool):
                value = int(value)
        elif name in _SUM:
            value = float(np.sum(_values(rows, name)))
        elif name == "periodic":
            value = all(bool(r.get("periodic")) for r in rows)
        elif name == "t_start":
            value = min(float(r["t_start"]) for r in rows)
        elif name == "t_end":
            value = max(float(r["t_end"]) for r in rows)
        elif name.endswith("_stderr") and name[: -len("_stderr")] in _SPREAD:
            continue  # written below, with the spread
        out[name] = value
        if name == "cp_flap":
            out.update(_spread_columns(rows))
        if plate and name == plate[-1]:
            out.update(_plate_spread_columns(rows, plate))
    if "ct_spread" not in out:
        out.update(_spread_columns(rows))
    wall = out.get("wall_s", 0.0)
    if "steps_per_s" in out:
        out["steps_per_s"] = float(np.sum(_values(rows, "n_steps"))) / wall if wall > 0 else math.inf
    return out


def _spread_columns(rows: list[dict]) -> dict:
    """Standard error of the replica mean, n_replicas, spread and mean cycle standard error.

    The spread is the standard deviation over the replicas (N − 1 degrees of freedom; NaN for N = 1),
    the standard error spread / √N.
    """
    n = len(rows)
    spread = {q: float(np.std(_values(rows, q), ddof=1)) if n > 1 else math.nan for q in _SPREAD}
    cols = {f"{q}_stderr": spread[q] / math.sqrt(n) for q in _SPREAD}
    cols["n_replicas"] = n
    cols.update({f"{q}_spread": spread[q] for q in _SPREAD})
    cols.update({f"{q}_cycle_stderr": float(np.mean(_values(rows, f"{q}_stderr"))) for q in _SPREAD})
    return cols


def _circular_mean_deg(values: np.ndarray) -> float:
    """The circular mean of angles [deg] in (−180, 180]; the one value itself for a single replica."""
    if values.size == 1:
        return float(values[0])
    z = np.mean(np.exp(1j * np.radians(values)))
    mean = math.degrees(math.atan2(z.imag, z.real))
    return 180.0 if mean == -180.0 else mean


def _wrapped_deg(values: np.ndarray, about: float) -> np.ndarray:
    """``values − about`` [deg] wrapped into [−180, 180] (small differences kept to their last bits)."""
    d = values - about
    return d - 360.0 * np.round(d / 360.0)


def _plate_spread_columns(rows: list[dict], names) -> dict:
    """``q_spread`` and ``q_stderr`` of a flexible plate's statistics ``names`` over the replicas.

    The spread is the standard deviation over the replicas (N − 1 degrees of freedom; NaN for N = 1),
    of an angle that of its differences from the circular mean; the standard error spread / √N.
    """
    n = len(rows)
    cols = {}
    for q in names:
        v = _values(rows, q)
        if q in _ANGLE_DEG:
            v = _wrapped_deg(v, _circular_mean_deg(v))
        spread = float(np.std(v, ddof=1)) if n > 1 else math.nan
        cols[f"{q}_spread"] = spread
        cols[f"{q}_stderr"] = spread / math.sqrt(n)
    return cols


def evaluate_replicated(case: dict, threads: int | None = 1) -> dict:
    """Run the point's replicas one after the other here and combine them.

    This is for a single caller; a sweep spreads the replicas over its workers with :func:`run_cases`.

    Parameters
    ----------
    case : dict
        The point's resolved case, with ``[run] replicas``.
    threads : int or None, optional
        numba threads for each run.

    Returns
    -------
    dict
        The combined row (:func:`combine_replicas`).
    """
    from .evaluate import evaluate_point

    return combine_replicas(case, [evaluate_point(c, threads) for c in replica_cases(case)])


def run_cases(cases: list[dict], on_result, workers: int | None = None, scheduler: str | None = None,
              on_run=None) -> int:
    """Evaluate sweep points, replicas spread over the runner's workers like any other run.

    Parameters
    ----------
    cases : list of dict
        The points' resolved cases; a case with ``[run] replicas`` stands for its replicas.
    on_result : callable
        Called with each point's row as soon as the point is complete (all its replicas), in any
        order.
    workers : int, optional
        Local processes, or with ``scheduler`` the LocalCluster's size.
    scheduler : str, optional
        A dask scheduler address, or "local"; None: local processes.
    on_run : callable, optional
        Called with each run's row (a replica's, or a plain point's), e.g. for a progress bar.

    Returns
    -------
    int
        The number of runs (replicas counted one by one).
    """
    runs, run_keys = [], []
    slots = {}                         # run key -> [(point index, replica index)]
    waiting = {}                       # point index -> list of replica rows (None until done)
    for i, case in enumerate(cases):
        group = replica_cases(case) if replica_count(case) is not None else [case]
        if replica_count(case) is not None:
            waiting[i] = [None] * len(group)
        for k, c in enumerate(group):
            key = case_key(c)
            if key not in slots:
                slots[key] = []
                runs.append(c)
                run_keys.append(key)
            slots[key].append((i, k))

    def on_row(row: dict) -> None:
        """Pass a run's row on: a plain point's at once, a replica's once all of its point's replicas are in."""
        if on_run is not None:
            on_run(row)
        for i, k in slots.get(row.get("key"), ()):
            if i not in waiting:
                on_result(row)
                continue
            parts = waiting[i]
            parts[k] = row
            if all(p is not None for p in parts):
                del waiting[i]
                on_result(combine_replicas(cases[i], parts))

    if scheduler:
        from .distributed import run_dask

        run_dask(runs, run_keys, on_row, scheduler, workers)
    else:
        from .local import run_local

        run_local(runs, on_row, workers)
    return len(runs)
