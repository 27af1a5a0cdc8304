"""Live view of a running recording: a ``Recorder`` listener that streams to a Rerun viewer.

::

    from ldvm_cosim.recording import Recorder
    from ldvm_cosim.recording.live import LiveViewer

    live = LiveViewer(solver.config)                 # spawns a viewer (or connect="rerun+http://...")
    with Recorder(solver, "run.mcap", snapshot_every=10, listeners=[live]) as rec:
        ...

Same entities, colours and layout as the file replay (:mod:`.scene`). To keep the cost per step
small, steps are buffered and sent as columns with each snapshot (and at the end), so the viewer
updates at the snapshot rate. Differences from the replay, which sees the whole run: the strength
that gets full colour only grows as stronger vortices appear, and the foil-following frame is
anchored at the first snapshot.

``add_live_viewer(recorder, ...)`` attaches one to an existing recorder (for a ``--rerun`` flag).
"""

from __future__ import annotations

import numpy as np

from . import scene
from .messages import INPUT_FIELDS

__all__ = ["LiveViewer", "add_live_viewer"]

_COLUMNS = ("step", "t", "u", "dt", "cl", "cd", "cm", "ch", "lesp", "gust", *INPUT_FIELDS)


class LiveViewer:
    """Streams ``on_step`` / ``on_snapshot`` messages of a :class:`~.writer.Recorder` to Rerun.

    Steps are buffered and sent as columns with each snapshot (and at the end).

    Parameters
    ----------
    config : SolverConfig
        The run's configuration (logged as static data; its ``lesp_crit`` and ``chord`` set the view).
    spawn : bool, optional
        Start a native viewer (default when no ``connect`` URL is given).
    connect : str, optional
        The gRPC URL of a running viewer.
    stream : rerun.RecordingStream, optional
        Your own stream (then neither spawned nor connected here).
    recording_id : str, optional
        The Rerun recording id of a new stream.

    Attributes
    ----------
    stream : rerun.RecordingStream
        Where the messages go.
    """

    def __init__(self, config, *, spawn: bool | None = None, connect: str | None = None, stream=None,
                 recording_id: str | None = None):
        import rerun as rr

        from .. import __version__

        self._config = config.as_dict()
        self._lesp_crit = config.lesp_crit
        if stream is None:
            stream = rr.RecordingStream(scene.APP_ID, recording_id=recording_id)
            bp = scene.blueprint(modes=config.n_modes > 0)
            if connect is not None:
                stream.connect_grpc(connect, default_blueprint=bp)
            elif spawn is None or spawn:
                stream.spawn(default_blueprint=bp)
        self.stream = stream
        self._scales = {0: 0.0, 1: 0.0}
        c = float(config.chord)
        scene.log_static(stream, self._config, __version__, {0: 1.0, 1: 1.0}, (-0.75 * c, 8.0 * c))
        # (column, Step field, entry) of the modal series: q_j and q_force_j, j from 1
        self._modal = tuple((f"{field}_{j + 1}", field, j) for field in ("q", "q_force")
                            for j in range(config.n_modes))
        self._columns = _COLUMNS + tuple(name for name, _, _ in self._modal)
        self._rows = {k: [] for k in self._columns}
        self._travelled = 0.0
        self._c0: float | None = None

    def on_step(self, msg) -> None:
        """Buffer one ``Step`` message (sent with the next snapshot)."""
        rows = self._rows
        for k in _COLUMNS:
            rows[k].append(getattr(msg, k))
        for name, field, j in self._modal:
            rows[name].append(getattr(msg, field)[j])
        self._travelled += msg.u * msg.dt

    def _send_rows(self) -> None:
        """Send the buffered steps as columns, if any."""
        if not self._rows["step"]:
            return
        cols = {k: np.asarray(v) for k, v in self._rows.items()}
        scene.send_step_columns(self.stream, cols, self._lesp_crit)
        self._rows = {k: [] for k in self._columns}

    def on_snapshot(self, msg) -> None:
        """Send the buffered steps, then the wake snapshot ``msg``.

        The strength that gets full colour (the 95th percentile of |Γ| per kind) only grows as stronger
        vortices appear; the foil-following frame is anchored at the first snapshot.
        """
        self._send_rows()
        gamma = np.asarray(msg.gamma)
        kind = np.asarray(msg.kind)
        for k in (0, 1):
            g = np.abs(gamma[kind == k])
            if g.size:
                self._scales[k] = max(self._scales[k], float(np.percentile(g, 95)))
        if self._c0 is None and len(msg.camber_x):
            self._c0 = float(msg.camber_x[0]) + self._travelled
        x_ref = (self._c0 or 0.0) - self._travelled
        scales = {k: (v if v > 0 else 1.0) for k, v in self._scales.items() if k != "gust"}
        if len(msg.gust_x):  # the largest gust so far is drawn GUST_ARROW_CHORDS long
            seen = scene.gust_scale([msg.gust_w, [msg.gust_upstream]])
            self._scales["gust"] = max(self._scales.get("gust", 0.0), seen)
            scales["gust"] = self._scales["gust"]
        scene.log_snapshot(self.stream, msg, x_ref, scales)

    def on_close(self) -> None:
        """Send the remaining steps and flush the stream."""
        self._send_rows()
        self.stream.flush()


def add_live_viewer(recorder, *, spawn: bool | None = None, connect: str | None = None) -> LiveViewer:
    """Attach a :class:`LiveViewer` to ``recorder`` (from now on) and return it.

    Parameters
    ----------
    recorder : Recorder
        The recorder.
    spawn, connect
        As for :class:`LiveViewer`.

    Returns
    -------
    LiveViewer
        The viewer, already a listener of ``recorder``.
    """
    live = LiveViewer(recorder.solver.config, spawn=spawn, connect=connect)
    recorder.add_listener(live)
    return live
