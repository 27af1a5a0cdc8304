"""Replay a recording as a laid-out Rerun recording (saved ``.rrd``, spawned viewer, or gRPC).

``replay("run.mcap", save="run.rrd")`` writes a Rerun file holding the foil and flap, the wake in a
frame that follows the foil, the load, LESP and input time series on a ``step`` and a ``time``
timeline, the gust (its field in the snapshots, the per-step value as a series) when the run has
one, the modal coordinates q_j and generalised forces C_Qj when it has modes (its camber line, drawn
per snapshot, is then the deformed one), and the default blueprint (see :mod:`.scene` for the entities and colours). The same file
opened directly (``rerun run.mcap``) shows the raw protobuf fields instead, decoded by Rerun.

Requires ``rerun-sdk`` 0.41 (``pip install ldvm-cosim[view]``). The output depends only on the
recording (the Rerun recording id is derived from the file's bytes).
"""

from __future__ import annotations

import hashlib
import uuid
import warnings
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from . import scene
from .reader import Recording, read_recording

__all__ = ["replay", "log_recording", "ReplaySummary", "default_bounds"]


@dataclass(frozen=True)
class ReplaySummary:
    """What was logged: number of step rows and of snapshots, and the entity paths.

    Attributes
    ----------
    steps : int
        Step rows.
    snapshots : int
        Wake snapshots.
    entities : tuple of str
        The entity paths, sorted.
    complete_source : bool
        Whether the recording was complete.
    """

    steps: int
    snapshots: int
    entities: tuple[str, ...]
    complete_source: bool


def default_bounds(rec: Recording, frame: scene.FollowFrame) -> tuple[tuple[float, float], tuple[float, float]]:
    """Initial view ranges (x', z) [length]: the foil and up to 8 chords of wake, all of the heave.

    Parameters
    ----------
    rec : Recording
        The recording.
    frame : scene.FollowFrame
        The foil-following frame (x' = x − x_ref).

    Returns
    -------
    tuple of tuple of float
        ((x'_min, x'_max), (z_min, z_max)).
    """
    c = float(rec.config_dict.get("chord", 1.0))
    x_hi, z_lo, z_hi = 2.0 * c, -0.75 * c, 0.75 * c
    if len(rec.snapshots):
        last = rec.snapshots[-1]
        if len(last):
            x_hi = max(x_hi, min(float(np.max(last.x)) - frame.x_ref(last.step), 8.0 * c))
    if rec.steps.n_rows:
        h = rec.steps["h"]
        z_lo = min(z_lo, float(np.min(h)) - 0.75 * c)
        z_hi = max(z_hi, float(np.max(h)) + 0.75 * c)
    return (-0.75 * c, x_hi + 0.25 * c), (z_lo, z_hi)


def log_recording(rec: Recording, stream) -> ReplaySummary:
    """Log everything of ``rec`` to the Rerun ``stream`` (static styles, series, snapshots).

    Parameters
    ----------
    rec : Recording
        The recording.
    stream : rerun.RecordingStream
        Where to log.

    Returns
    -------
    ReplaySummary
        What was logged.
    """
    frame = scene.FollowFrame.from_recording(rec)
    scales = {k: scene.strength_scale([s.gamma[s.kind == k] for s in rec.snapshots]) for k in (0, 1)}
    has_field = any(s.gust_x.size for s in rec.snapshots)
    if has_field:
        scales["gust"] = scene.gust_scale([s.gust_w for s in rec.snapshots] + [[s.gust_upstream for s in rec.snapshots]])
    x_range, _ = default_bounds(rec, frame)
    scene.log_static(stream, rec.config_dict, rec.version, scales, x_range)
    scene.send_step_columns(stream, rec.steps, rec.config_dict.get("lesp_crit"))
    for snap in rec.snapshots:
        scene.log_snapshot(stream, snap, frame.x_ref(snap.step), scales)
    entities = {"/info", "/world", "/world/reference", "/world/foil/camber", "/world/wake/tev", "/world/wake/lev"}
    entities.update(f"/{p}" for p in scene.SERIES if ("crit" not in p or rec.config_dict.get("lesp_crit") is not None)
                    and (p != scene.GUST_SERIES or "gust" in list(rec.steps)))
    if has_field:
        entities.update({"/world/gust/profile", "/world/gust/arrows", "/world/gust/chord"})
    if rec.steps.n_modes:
        entities.update(f"/{p}" for p in scene.modal_series(rec.steps.n_modes))
    if rec.config_dict.get("hinge") is not None:
        entities.update({"/world/foil/flap", "/world/foil/hinge"})
    return ReplaySummary(rec.steps.n_rows, len(rec.snapshots), tuple(sorted(entities)), rec.complete)


def _recording_id(path: Path) -> str:
    """A Rerun recording id derived from the file's bytes (SHA-256).

    So that the output depends only on the recording.
    """
    digest = hashlib.sha256(path.read_bytes()).digest()
    return str(uuid.UUID(bytes=digest[:16]))


def replay(source, *, save=None, spawn: bool = False, connect: str | None = None) -> ReplaySummary:
    """Replay the recording ``source`` (a path, or a :class:`Recording`) into Rerun.

    An incomplete recording (killed writer) is replayed up to where it breaks, with a warning.

    Parameters
    ----------
    source : str or Path or Recording
        The recording.
    save : str or Path, optional
        Path of an ``.rrd`` to write, with the default blueprint.
    spawn : bool, optional
        Start a native viewer.
    connect : str, optional
        gRPC URL of a running viewer, e.g. ``rerun+http://127.0.0.1:9876/proxy``.

    Returns
    -------
    ReplaySummary
        What was logged.

    Raises
    ------
    ValueError
        If no sink is given.
    """
    import rerun as rr

    if save is None and not spawn and connect is None:
        raise ValueError("replay: give at least one of save=, spawn=True, connect=")
    if isinstance(source, Recording):
        rec = source
    else:
        rec = read_recording(source, strict=False)
        if not rec.complete:
            warnings.warn(f"{source}: incomplete recording ({rec.stop_reason}); replaying what is readable",
                          stacklevel=2)
    stream = rr.RecordingStream(scene.APP_ID, recording_id=_recording_id(Path(rec.path)), send_properties=False)
    frame = scene.FollowFrame.from_recording(rec)
    x_range, z_range = default_bounds(rec, frame)
    bp = scene.blueprint(x_range, z_range, gust="gust" in list(rec.steps) and bool(np.any(rec.steps["gust"] != 0.0)),
                         modes=rec.steps.n_modes > 0)
    sinks = []
    if save is not None:
        Path(save).parent.mkdir(parents=True, exist_ok=True)
        sinks.append(rr.FileSink(str(save)))
    if connect is not None or spawn:
        if spawn:
            stream.spawn(connect=False)
        sinks.append(rr.GrpcSink(connect) if connect else rr.GrpcSink())
    if len(sinks) == 1 and save is not None:
        stream.save(str(save), default_blueprint=bp)
    else:
        stream.set_sinks(*sinks, default_blueprint=bp)
    try:
        summary = log_recording(rec, stream)
    finally:
        stream.flush()
        stream.disconnect()
    return summary
