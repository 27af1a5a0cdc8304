"""A sweep point's resolved case made runnable: the :class:`ldvm_cosim.case.Case` and its analysis options.

Reading a sweep file (:mod:`.spec`, which builds every point to report a bad key before anything
runs) and running a point (:mod:`.evaluate`) both need this step. It lives in its own module so
that the imports go one way only: :mod:`.evaluate` uses :mod:`.spec` (for the point's key) and this
module, :mod:`.spec` uses this module, and this module uses neither.
"""

from __future__ import annotations

import copy
import math

__all__ = ["build_case"]


def _analysis_options(d: dict) -> dict:
    """Checked ``[analysis]`` options of a point, as keyword arguments of the cycle analysis.

    Parameters
    ----------
    d : dict
        The point's ``[analysis]`` table (``cycles``, ``skip``, ``tol``; all optional).

    Returns
    -------
    dict
        ``cycles`` (None for automatic, else a 1-based inclusive pair), ``skip`` and ``tol``.

    Raises
    ------
    ValueError
        If ``cycles`` is neither "auto" nor a pair of integers, ``skip`` is not an integer >= 0, or
        ``tol`` is not a number > 0.
    """
    cycles = d.get("cycles", "auto")
    if cycles != "auto":
        if not (isinstance(cycles, list) and len(cycles) == 2 and all(isinstance(c, int) for c in cycles)):
            raise ValueError(f"[analysis] cycles = {cycles!r}: must be \"auto\" or [first, last] (integers)")
        cycles = tuple(cycles)
    else:
        cycles = None
    skip = d.get("skip", 1)
    if not (isinstance(skip, int) and not isinstance(skip, bool) and skip >= 0):
        raise ValueError(f"[analysis] skip = {skip!r}: must be an integer >= 0")
    tol = d.get("tol", 0.01)
    if not (isinstance(tol, (int, float)) and not isinstance(tol, bool) and tol > 0):
        raise ValueError(f"[analysis] tol = {tol!r}: must be a number > 0")
    return {"cycles": cycles, "skip": skip, "tol": float(tol)}


# the motion parameter that a replica perturbs, by motion kind (radians; a ``_deg`` key is in degrees)
PERTURBED_PARAMETER = {"anderson": "alpha0", "harmonic": "alpha_amp"}
DEFAULT_PERTURBATION = 1e-9  # rad


def _replica_options(replicas, perturbation, motion: dict) -> dict:
    """Checked ``[run] replicas`` and ``[run] perturbation`` of a point (see :mod:`.replicas`).

    Parameters
    ----------
    replicas : int or None
        Runs of the point (None: a single, unperturbed run, as without the key).
    perturbation : float or None
        The step ε [rad] of the perturbation k·ε (default :data:`DEFAULT_PERTURBATION`).
    motion : dict
        The point's ``[motion]`` table (its kind decides the perturbed parameter).

    Returns
    -------
    dict
        ``replicas`` and ``perturbation``.

    Raises
    ------
    ValueError
        If a perturbation is given without replicas, ``replicas`` is not an integer >= 1, the
        perturbation is not in (0, 1e-3] rad, or the motion kind has no pitch amplitude to perturb.
    """
    if replicas is None:
        if perturbation is not None:
            raise ValueError("[run] perturbation needs [run] replicas")
        return {"replicas": None, "perturbation": DEFAULT_PERTURBATION}
    if isinstance(replicas, bool) or not isinstance(replicas, int) or replicas < 1:
        raise ValueError(f"[run] replicas = {replicas!r}: must be an integer >= 1")
    eps = DEFAULT_PERTURBATION if perturbation is None else perturbation
    if isinstance(eps, bool) or not isinstance(eps, (int, float)) or not (0 < eps <= 1e-3):
        raise ValueError(f"[run] perturbation = {eps!r}: must be an angle in radians, 0 < perturbation <= 1e-3")
    kind = motion.get("kind")
    if kind not in PERTURBED_PARAMETER:
        raise ValueError(f"[run] replicas: motion kind {kind!r} has no pitch amplitude to perturb "
                         f"(replicas work with {sorted(PERTURBED_PARAMETER)})")
    return {"replicas": replicas, "perturbation": float(eps)}


def build_case(case: dict):
    """The point's :class:`ldvm_cosim.case.Case` and its analysis options.

    ``case`` holds the case-file sections (``solver``, ``motion``, ``run``) plus the sweep-only
    ``[analysis]``, ``[run] steps_per_cycle`` (dt = period / steps_per_cycle, the count raised so that
    dt <= ``[run] max_dt`` when that is given) and ``[run] replicas`` / ``perturbation``
    (:mod:`.replicas`; checked here, returned as the options ``replicas`` (None without) and
    ``perturbation``; the case built is the unperturbed one). The case-file part goes through
    :func:`ldvm_cosim.case.parse_case`, so it is checked exactly as a case file is.

    Parameters
    ----------
    case : dict
        The point's resolved case (nested sections, plain data); not modified.

    Returns
    -------
    parsed : Case
        The runnable case (dt and the number of steps set from ``steps_per_cycle`` if given).
    options : dict
        ``cycles``, ``skip``, ``tol`` (the cycle analysis's), ``replicas`` and ``perturbation``.

    Raises
    ------
    ValueError
        For a bad key or value: those of :func:`ldvm_cosim.case.parse_case`, ``max_dt`` without
        ``steps_per_cycle``, ``steps_per_cycle`` not an integer >= 4 or without ``[run] cycles``, a
        ``max_dt`` that is not > 0, or a motion that is not periodic (the analysis averages cycles).
    """
    import tomli_w

    from ..case import parse_case

    case = copy.deepcopy(case)
    options = _analysis_options(case.pop("analysis", {}))
    run = case.setdefault("run", {})
    spc = run.pop("steps_per_cycle", None)
    max_dt = run.pop("max_dt", None)
    options.update(_replica_options(run.pop("replicas", None), run.pop("perturbation", None),
                                    case.get("motion", {})))
    parsed = parse_case(tomli_w.dumps(case), name="point")
    if max_dt is not None and spc is None:
        raise ValueError("[run] max_dt needs [run] steps_per_cycle")
    if spc is not None:
        if isinstance(spc, bool) or not isinstance(spc, int) or spc < 4:
            raise ValueError(f"[run] steps_per_cycle = {spc!r}: must be an integer >= 4")
        if parsed.period is None:
            raise ValueError("[run] steps_per_cycle needs a periodic motion (harmonic or anderson)")
        if "cycles" not in run:
            raise ValueError("[run] steps_per_cycle needs [run] cycles (the run's length in cycles)")
        if max_dt is not None:
            if isinstance(max_dt, bool) or not isinstance(max_dt, (int, float)) or not max_dt > 0:
                raise ValueError(f"[run] max_dt = {max_dt!r}: must be a time step > 0")
            spc = max(spc, int(math.ceil(parsed.period / max_dt - 1e-9)))
        parsed.config = parsed.config.replace(dt=parsed.period / spc)
        parsed.n_steps = int(round(float(run["cycles"]) * spc))
    if parsed.period is None:
        raise ValueError("a sweep point needs a periodic motion (harmonic or anderson): the analysis averages cycles")
    return parsed, options
