"""A recorded limit-cycle run read back as a coupled history.

So that its figure can be drawn again without re-running it.
"""

from __future__ import annotations

import math

import numpy as np

from ..aero.state import BodyState

__all__ = ["history_from_recording"]


def history_from_recording(path):
    """The coupled history of a run recorded by :func:`~.workflow.run_limit_cycle` (MCAP), to re-plot it.

    The recording has every accepted step (motion and loads); the initial pitch comes from its
    ``run`` metadata (``alpha0_deg``), and the speed index is put in ``meta``.

    Parameters
    ----------
    path : str or Path
        The MCAP recording.

    Returns
    -------
    CouplingHistory
        The :class:`~ldvm_cosim.coupling.CouplingHistory`; information columns are NaN, and ``meta``
        holds ``lesp_crit`` and ``speed_index`` when recorded.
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
