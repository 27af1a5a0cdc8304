"""Shared pieces of the FMU tests and benchmarks: one build per folder, the Python reference run.

:func:`built_fmu` builds ``LdvmAero.fmu`` (or ``LdvmSection.fmu``) into a folder of the caller's
choosing and returns the same path on later calls, so several test modules share one build. The
folder may be shared by several processes (pytest-xdist's workers): the first one to ask builds, under
a file lock (``filelock``, from the test extras; without it, no lock: one process per folder), and
the others wait for it and use its FMU. :func:`reference_run` runs the Python API over the same
motion the way the FMU does (reset to the initial state, then one ``step`` per communication step).
"""

from __future__ import annotations

import contextlib
import os
import shutil
import tempfile
from pathlib import Path

from ..aero.state import BodyState
from .aero.variables import BODY_INPUT_NAMES

__all__ = ["built_fmu", "reference_run", "harmonic_motion"]

_BUILT: dict[str, Path] = {}


def built_fmu(folder, *, bundle_package: bool = True, model: str = "aero") -> Path:
    """``LdvmAero.fmu`` (``model="section"``: ``LdvmSection.fmu``) built into ``folder``.

    Once per folder, model and option, across processes: a process that finds the FMU already built
    in ``folder`` (by itself or by another process) uses it. The build runs under a file lock and
    lands in ``folder`` by an atomic rename, so a waiting process never sees half an FMU.

    Parameters
    ----------
    folder : str or Path
        Where to build (e.g. a folder that pytest-xdist's workers share); the FMU goes into its
        ``bundled/`` or ``plain/`` subfolder.
    bundle_package : bool, optional
        As for :func:`~.build.build_fmu`.
    model : str, optional
        "aero", "section" or "plate".

    Returns
    -------
    Path
        The FMU.
    """
    from .build import MODELS, build_fmu

    try:
        from filelock import FileLock
    except ImportError:  # outside the test extras: one process per folder
        FileLock = None

    key = f"{Path(folder).resolve()}:{model}:bundle={bundle_package}"
    path = _BUILT.get(key)
    if path is None or not path.is_file():
        path = Path(folder) / ("bundled" if bundle_package else "plain") / f"{MODELS[model].identifier}.fmu"
        path.parent.mkdir(parents=True, exist_ok=True)
        with FileLock(str(path) + ".lock") if FileLock else contextlib.nullcontext():
            if not path.is_file():
                scratch = Path(tempfile.mkdtemp(prefix=".building-", dir=path.parent))
                try:
                    built = build_fmu(scratch / path.name, model=model, bundle_package=bundle_package)
                    os.replace(built, path)
                finally:
                    shutil.rmtree(scratch, ignore_errors=True)
        _BUILT[key] = path
    return path


def harmonic_motion(t, *, alpha0=0.05, h0=0.1, beta0=0.03, omega=1.2, phase_beta=0.7):
    """Pitch α = α0 sin ωt, heave h = h0 cos ωt, flap β = β0 sin(ωt + φ), with their exact rates.

    Parameters
    ----------
    t : array_like
        The times.
    alpha0, beta0 : float, optional
        Amplitudes [rad].
    h0 : float, optional
        Heave amplitude [length].
    omega : float, optional
        ω [rad/time].
    phase_beta : float, optional
        φ [rad].

    Returns
    -------
    dict of ndarray
        The arrays at the times ``t`` (names as the FMU inputs).
    """
    import numpy as np

    t = np.asarray(t, dtype=float)
    w = omega
    return {
        "alpha": alpha0 * np.sin(w * t), "alpha_dot": alpha0 * w * np.cos(w * t),
        "h": h0 * np.cos(w * t), "h_dot": -h0 * w * np.sin(w * t),
        "beta": beta0 * np.sin(w * t + phase_beta), "beta_dot": beta0 * w * np.cos(w * t + phase_beta),
    }


def reference_run(config, times, signals, fields=("cl", "cd", "cm", "ch", "lesp", "n_tev")):
    """Loads of the Python API for the motion ``signals`` at the communication points ``times``.

    ``reset`` to the state at times[0], then ``step(state(t_{k+1}), t_{k+1} − t_k)``, the way the FMU
    does.

    Parameters
    ----------
    config : SolverConfig
        The solver's configuration.
    times : sequence of float
        The communication points.
    signals : dict of array_like
        The inputs by name at those points (missing ones are 0).
    fields : sequence of str, optional
        The load fields returned.

    Returns
    -------
    list of tuple
        ``fields`` of the loads, one tuple per step.
    """
    from ..aero.solver import AeroSolver

    body_names = BODY_INPUT_NAMES

    def state(k):
        """The body state at communication point ``k``."""
        return BodyState(*(float(signals[n][k]) if n in signals else 0.0 for n in body_names))

    solver = AeroSolver(config)
    solver.reset(state(0))
    out = []
    for k in range(len(times) - 1):
        if "gust_velocity" in signals:
            loads = solver.step(state(k + 1), times[k + 1] - times[k], float(signals["gust_velocity"][k + 1]))
        else:
            loads = solver.step(state(k + 1), times[k + 1] - times[k])
        out.append(tuple(getattr(loads, f) for f in fields))
    return out
