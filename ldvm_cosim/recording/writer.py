"""The recorder: wraps an ``AeroSolver`` and writes one MCAP file per run.

::

    with Recorder(solver, "run.mcap", snapshot_every=10, case_file="case.toml") as rec:
        for state in motion:
            loads = rec.step(state, dt)      # exactly solver.step(state, dt), plus one Step message
        rec.snapshot()                       # a wake snapshot on demand

File layout (see ``recordings/README.md``): the header; metadata records ``ldvm_cosim``, ``config``
(and ``run``); the case file as an attachment; then zstd-compressed chunks holding the ``/step``
messages and the ``/wake`` snapshots. Everything before the first message (header, metadata,
attachment, schemas, channels) is handed to the OS when the recorder opens. The chunk in progress
is closed and handed to the OS after every snapshot and, independently of the snapshot interval,
after ``flush_every`` steps or ``flush_seconds`` of wall-clock time, whichever comes first: a killed
run loses at most the steps of one chunk. ``recover`` rebuilds the index of such a file. Log time =
simulation time in ns; with ``flush_seconds=None`` nothing depends on the wall clock, so the same
run gives the same bytes (with a time bound the chunk boundaries may differ, the messages do not).

Errors: a step the solver refuses (``ValueError``) writes nothing and leaves the file valid. Leaving
the ``with`` block by an exception still finishes the file (final snapshot, index, footer).
"""

from __future__ import annotations

import os
import time
import warnings
from pathlib import Path

from mcap.data_stream import RecordBuilder
from mcap.records import Channel, Schema
from mcap.well_known import MessageEncoding, SchemaEncoding
from mcap.writer import CompressionType, Writer

from . import metadata as md
from .messages import StepFiller, snapshot_message
from .schema import PACKAGE, STEP_TYPE, WAKE_TYPE, file_descriptor_set_bytes

__all__ = ["Recorder", "FLUSH_EVERY", "FLUSH_SECONDS"]

#: Default bound on the steps a killed run can lose: the chunk in progress is handed to the OS after
#: this many steps (about 23 kB of messages before compression: small chunks, still well compressed).
FLUSH_EVERY = 100
#: Default bound in wall-clock seconds: the chunk in progress is handed to the OS at the first step
#: taken this long after the last flush (matters for slow steps, e.g. an FMU waiting on its master).
FLUSH_SECONDS = 1.0

_COMPRESSION = {"zstd": CompressionType.ZSTD, "lz4": CompressionType.LZ4, "none": CompressionType.NONE}
_MEDIA_TYPES = {".toml": "application/toml", ".json": "application/json", ".yaml": "application/yaml",
                ".yml": "application/yaml", ".txt": "text/plain", ".csv": "text/csv"}


def _library_string() -> str:
    """The MCAP header's library field: deterministic (versions only)."""
    import mcap

    from .. import __version__

    return f"ldvm-cosim/{__version__} mcap-python/{getattr(mcap, '__version__', '?')}"


def _case_attachment(case_file):
    """``(name, media type, bytes)`` of the case-file attachment, or None."""
    if case_file is None:
        return None
    if isinstance(case_file, tuple):
        name, data = case_file
        name = str(name)
        data = data.encode("utf-8") if isinstance(data, str) else bytes(data)
    else:
        path = Path(case_file)
        name, data = path.name, path.read_bytes()
    return name, _MEDIA_TYPES.get(Path(name).suffix.lower(), "application/octet-stream"), data


class Recorder:
    """Record every step of ``solver`` and periodic wake snapshots to the MCAP file ``path``.

    Parameters
    ----------
    solver : AeroSolver
        Anything with ``step``, ``time``, ``step_count``, ``config``, ``wake``, ``camber_line()`` and
        ``hinge_point()``. It is used, never modified, by the recorder.
    path : str or Path
        The ``.mcap`` file to write (replaced if it exists; parent folders are created).
    snapshot_every : int or None, optional
        Take a wake snapshot whenever the solver's step count passes a multiple of this (K steps);
        ``0`` or ``None``: only on demand (:meth:`snapshot`) and at the end.
    case_file : str or Path or tuple, optional
        Optional case file (e.g. TOML) to store as an MCAP attachment, byte for byte: a path, or a
        ``(name, bytes)`` pair for a case held in memory.
    metadata : dict, optional
        Optional extra ``{key: value}`` stored as the ``run`` metadata record (values as strings,
        non-strings as JSON). Keep it deterministic (no dates) if you want identical files.
    final_snapshot : bool, optional
        Take a snapshot of the final state when closing (unless the last step already has one).
    compression : str, optional
        "zstd" (default), "lz4" or "none".
    chunk_size : int, optional
        [bytes]: closes a chunk early if it grows beyond this between two flushes.
    flush_every : int or None, optional
        Close the chunk in progress and hand it to the OS after this many steps (N, default
        :data:`FLUSH_EVERY`), whatever the snapshot interval; ``None`` or ``0``: no step bound.
        A process killed outright loses at most the steps since the last flush.
    flush_seconds : float or None, optional
        Also flush at the first step taken ``flush_seconds`` (T, default :data:`FLUSH_SECONDS`) of
        wall-clock time or more after the last flush; ``None``: no time bound, and the file's bytes
        depend only on the run (the chunk boundaries otherwise depend on the machine's speed).
    listeners : iterable, optional
        Objects with ``on_step(step_message)`` and ``on_snapshot(wake_message)`` (e.g. the live Rerun
        viewer of :mod:`ldvm_cosim.recording.live`); called after each write. A listener that raises
        is warned about and dropped; it never breaks the recording.

    Attributes
    ----------
    n_steps : int
        Step messages written.
    n_snapshots : int
        WakeSnapshot messages written.

    Raises
    ------
    ValueError
        On a negative or non-integer ``snapshot_every`` or ``flush_every``, an unknown
        ``compression``, or a ``flush_seconds`` that is not positive.
    """

    def __init__(
        self,
        solver,
        path,
        snapshot_every: int | None = 10,
        *,
        case_file=None,
        metadata: dict | None = None,
        final_snapshot: bool = True,
        compression: str = "zstd",
        chunk_size: int = 4 * 1024 * 1024,
        flush_every: int | None = FLUSH_EVERY,
        flush_seconds: float | None = FLUSH_SECONDS,
        listeners=(),
    ):
        """Check the options, open the file and write everything before the first message (see the class)."""
        if snapshot_every is not None and (int(snapshot_every) != snapshot_every or snapshot_every < 0):
            raise ValueError(f"snapshot_every = {snapshot_every!r}: must be a non-negative integer or None")
        if compression not in _COMPRESSION:
            raise ValueError(f"compression = {compression!r}: must be one of {sorted(_COMPRESSION)}")
        if flush_every is not None and (int(flush_every) != flush_every or flush_every < 0):
            raise ValueError(f"flush_every = {flush_every!r}: must be a non-negative integer or None")
        if flush_seconds is not None and not (float(flush_seconds) > 0.0):
            raise ValueError(f"flush_seconds = {flush_seconds!r}: must be a positive number of seconds or None")
        self.solver = solver
        self.path = Path(path)
        self.snapshot_every = int(snapshot_every or 0)
        self.final_snapshot = bool(final_snapshot)
        self._listeners = list(listeners)
        self._filler = StepFiller(solver.config.u_ref, getattr(solver.config, "n_modes", 0))
        self._last_snapshot_step: int | None = None
        self._next_snapshot_at = self._first_boundary(int(solver.step_count))
        self.n_steps = 0          # Step messages written
        self.n_snapshots = 0      # WakeSnapshot messages written
        self._closed = False
        self.flush_every = int(flush_every or 0)
        self.flush_seconds = None if flush_seconds is None else float(flush_seconds)
        self._unflushed = 0       # steps added since the last flush
        self._last_flush = time.monotonic()
        case = _case_attachment(case_file)

        self.path.parent.mkdir(parents=True, exist_ok=True)
        self._file = open(self.path, "wb")
        try:
            self._writer = Writer(self._file, chunk_size=int(chunk_size), compression=_COMPRESSION[compression])
            self._writer.start(profile="", library=_library_string())
            self._write_header_records(case, metadata)
            self._file.flush()
        except BaseException:
            self._file.close()
            raise

    # -- set-up -----------------------------------------------------------------------------------
    def _first_boundary(self, step_count: int) -> int | None:
        """The first multiple of ``snapshot_every`` after ``step_count`` (None without periodic snapshots)."""
        if not self.snapshot_every:
            return None
        return (step_count // self.snapshot_every + 1) * self.snapshot_every

    def _write_header_records(self, case, extra) -> None:
        """The metadata records, the case-file attachment, the schemas and the channels."""
        from .. import __version__

        w = self._writer
        w.add_metadata(md.SOFTWARE_RECORD, md.software_metadata(__version__, PACKAGE, self.snapshot_every))
        w.add_metadata(md.CONFIG_RECORD, md.config_metadata(self.solver.config))
        run = md.run_metadata(extra)
        if run:
            w.add_metadata(md.RUN_RECORD, run)
        if case is not None:
            name, media_type, data = case
            w.add_attachment(create_time=0, log_time=0, name=name, media_type=media_type, data=data)
        fds = file_descriptor_set_bytes()
        step_schema = w.register_schema(STEP_TYPE, SchemaEncoding.Protobuf, fds)
        wake_schema = w.register_schema(WAKE_TYPE, SchemaEncoding.Protobuf, fds)
        self._step_channel = w.register_channel(md.STEP_TOPIC, MessageEncoding.Protobuf, step_schema)
        self._wake_channel = w.register_channel(md.WAKE_TOPIC, MessageEncoding.Protobuf, wake_schema)
        self._write_schemas_and_channels_now(
            [Schema(id=step_schema, name=STEP_TYPE, encoding=SchemaEncoding.Protobuf, data=fds),
             Schema(id=wake_schema, name=WAKE_TYPE, encoding=SchemaEncoding.Protobuf, data=fds)],
            [Channel(id=self._step_channel, topic=md.STEP_TOPIC, message_encoding=MessageEncoding.Protobuf,
                     schema_id=step_schema, metadata={}),
             Channel(id=self._wake_channel, topic=md.WAKE_TOPIC, message_encoding=MessageEncoding.Protobuf,
                     schema_id=wake_schema, metadata={})])

    def _write_schemas_and_channels_now(self, schemas, channels) -> None:
        """Write the schema and channel records to the data section at once, outside any chunk.

        mcap's chunked ``Writer`` keeps them in the chunk builder, so they would reach the file only
        with the first chunk of messages: a run killed before that would leave a file whose
        messages cannot be decoded. MCAP allows these records outside chunks, and identical copies
        (the writer's own, in the first chunk and the summary) are allowed too. Nothing is buffered
        in the writer at this point (``start``, ``add_metadata`` and ``add_attachment`` write
        through), so the bytes land where the writer's offsets expect them.
        """
        builder = RecordBuilder()
        for record in (*schemas, *channels):
            record.write(builder)
        self._file.write(builder.end())

    # -- the step ---------------------------------------------------------------------------------
    def step(self, state, dt: float, gust: float = 0.0):
        """``solver.step(state, dt, gust)``, then one ``/step`` message (and a snapshot when due).

        Parameters
        ----------
        state : BodyState
            The body state at the end of the step.
        dt : float
            The step [time unit].

        Returns
        -------
        Loads
            The solver's ``Loads``, unchanged. If the solver raises, nothing is written.

        Raises
        ------
        RuntimeError
            If the recorder is closed.
        """
        self._check_open()
        loads = self.solver.step(state, dt, gust)
        msg = self._filler.fill(state, dt, loads, gust)
        log_time = md.time_to_ns(msg.t)
        self._writer.add_message(self._step_channel, log_time, msg.SerializeToString(), log_time,
                                 sequence=msg.step & 0xFFFFFFFF)
        self.n_steps += 1
        self._unflushed += 1
        self._notify("on_step", msg)
        nxt = self._next_snapshot_at
        if nxt is not None and self.solver.step_count >= nxt:
            self.snapshot()  # flushes
        elif self._flush_due():
            self.flush()
        return loads

    def _flush_due(self) -> bool:
        """True when ``flush_every`` steps are pending, or ``flush_seconds`` passed since the last flush."""
        if self.flush_every and self._unflushed >= self.flush_every:
            return True
        return self.flush_seconds is not None and time.monotonic() - self._last_flush >= self.flush_seconds

    def snapshot(self) -> int:
        """Write a ``/wake`` snapshot of the current state now and flush; returns its step index.

        A second call at the same step writes nothing more.

        Returns
        -------
        int
            The solver step of the snapshot.

        Raises
        ------
        RuntimeError
            If the recorder is closed.
        """
        self._check_open()
        step = int(self.solver.step_count)
        if self._last_snapshot_step == step:
            return step
        msg = snapshot_message(self.solver)
        log_time = md.time_to_ns(msg.t)
        self._writer.add_message(self._wake_channel, log_time, msg.SerializeToString(), log_time,
                                 sequence=step & 0xFFFFFFFF)
        self._last_snapshot_step = step
        self._next_snapshot_at = self._first_boundary(step)
        self.n_snapshots += 1
        self.flush()
        self._notify("on_snapshot", msg)
        return step

    def flush(self) -> None:
        """Close the chunk in progress and push everything written so far to the OS."""
        w = self._writer
        if hasattr(w, "flush"):
            w.flush()
        else:  # mcap < 1.2 has no public flush: close the chunk the same way finish() does
            w._Writer__finalize_chunk()  # noqa: SLF001
            self._file.flush()
        self._unflushed = 0
        self._last_flush = time.monotonic()

    def add_listener(self, listener) -> None:
        """Add a listener (``on_step``, ``on_snapshot``, optional ``on_close``) from now on."""
        self._listeners.append(listener)

    # -- pass-throughs ----------------------------------------------------------------------------
    @property
    def time(self) -> float:
        """The solver's time."""
        return self.solver.time

    @property
    def step_count(self) -> int:
        """The solver's step count."""
        return self.solver.step_count

    @property
    def closed(self) -> bool:
        """Whether the recorder is closed."""
        return self._closed

    # -- closing ----------------------------------------------------------------------------------
    def close(self) -> None:
        """Final snapshot (if asked and not already taken), then the index and footer. Idempotent."""
        if self._closed:
            return
        try:
            if self.final_snapshot and self.n_steps and self._last_snapshot_step != self.solver.step_count:
                try:
                    self.snapshot()
                except Exception as exc:  # never lose the file for want of a last snapshot
                    warnings.warn(f"Recorder: final snapshot failed ({exc!r}); closing without it", stacklevel=2)
            self._writer.finish()
        finally:
            self._closed = True
            self._file.close()
        for listener in self._listeners:
            close = getattr(listener, "on_close", None)
            if close is not None:
                try:
                    close()
                except Exception as exc:  # pragma: no cover - listener's own problem
                    warnings.warn(f"Recorder: listener {listener!r} failed on close: {exc!r}", stacklevel=2)

    def __enter__(self) -> "Recorder":
        """The recorder."""
        return self

    def __exit__(self, exc_type, exc, tb) -> None:
        """Close the recorder (the file is finished even when leaving by an exception)."""
        self.close()

    def _check_open(self) -> None:
        """``RuntimeError`` if the recorder is closed."""
        if self._closed:
            raise RuntimeError(f"Recorder for {os.fspath(self.path)!r} is closed")

    def _notify(self, method: str, msg) -> None:
        """Call ``method(msg)`` of every listener; one that raises is warned about and dropped."""
        for listener in list(self._listeners):
            try:
                getattr(listener, method)(msg)
            except Exception as exc:
                warnings.warn(f"Recorder: listener {listener!r} failed in {method} ({exc!r}); dropped", stacklevel=3)
                self._listeners.remove(listener)

    def __repr__(self) -> str:
        """The path, the counts and whether the recorder is open."""
        state = "closed" if self._closed else "open"
        return f"Recorder({os.fspath(self.path)!r}, {self.n_steps} steps, {self.n_snapshots} snapshots, {state})"
