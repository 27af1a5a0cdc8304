"""Reading a recording back: ``rec = read_recording("run.mcap")``.

* ``rec.steps`` — a :class:`StepTable`: one numpy column per ``Step`` field, in step order,
  ``rec.steps["cl"]`` or ``rec.steps.cl``. Real quantities are float64 (bit for bit what the solver
  returned), ``step``, ``n_tev``, ``n_lev`` int64, ``lev_shed`` and ``u_is_reference`` bool. ``t`` is
  the simulation time (also available as ``time``). A run with modes has the columns ``q_j``,
  ``q_dot_j`` and ``q_force_j`` (j from 1, as in the history of ``simulate``); ``rec.steps.n_modes``
  counts them and ``rec.steps.modal("q")`` stacks them.
* ``rec.snapshots`` — a :class:`Snapshots` sequence of :class:`WakeSnapshot`, in step order, with
  ``at_step(step)`` (exact) and ``at_time(t)`` (the latest at or before ``t``).
* ``rec.config`` — the run's ``SolverConfig``; ``rec.config_dict`` the plain dict it came from.
* ``rec.metadata`` — ``{record name: {key: value}}``; ``rec.version`` the ldvm-cosim version that
  wrote it; ``rec.attachments`` ``{name: bytes}``; ``rec.case_file`` ``(name, bytes)`` or None.
* ``rec.complete`` — False if the file had no footer (a killed writer); reading such a file needs
  ``strict=False``, and :func:`ldvm_cosim.recording.recover` makes a whole file out of it.

Messages are decoded with the schema stored in the file itself, so older files stay readable.
"""

from __future__ import annotations

import json
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from google.protobuf import descriptor_pb2, descriptor_pool, message_factory
from google.protobuf.descriptor import FieldDescriptor

from . import metadata as md
from .scan import scan

__all__ = ["read_recording", "Recording", "StepTable", "Snapshots", "WakeSnapshot", "IncompleteRecordingError"]


class IncompleteRecordingError(ValueError):
    """The file has no footer (its writer was killed): read with ``strict=False`` or ``recover`` it."""


def _dtype(field) -> np.dtype:
    """The numpy dtype of a ``Step`` field: bool, float64 for reals, int64 otherwise."""
    if field.type == FieldDescriptor.TYPE_BOOL:
        return np.dtype(bool)
    if field.type in (FieldDescriptor.TYPE_DOUBLE, FieldDescriptor.TYPE_FLOAT):
        return np.dtype(np.float64)
    return np.dtype(np.int64)


class StepTable(Mapping):
    """Named numpy columns of the ``/step`` topic (a read-only mapping; also ``table.cl``).

    ``table["time"]`` is ``t`` when there is no ``time`` column.

    Parameters
    ----------
    columns : dict of ndarray
        The columns; made read-only.
    """

    def __init__(self, columns: dict[str, np.ndarray]):
        self._columns = columns
        for col in columns.values():
            col.setflags(write=False)

    def __getitem__(self, name: str) -> np.ndarray:
        """The column ``name`` (``time``: ``t``)."""
        if name == "time" and "time" not in self._columns:
            return self._columns["t"]
        return self._columns[name]

    def __getattr__(self, name: str) -> np.ndarray:
        """The column ``name`` as an attribute."""
        try:
            return self[name]
        except KeyError:
            raise AttributeError(name) from None

    def __iter__(self):
        """The column names."""
        return iter(self._columns)

    def __len__(self) -> int:
        """Number of columns (use :attr:`n_rows` for the number of steps)."""
        return len(self._columns)

    @property
    def n_modes(self) -> int:
        """The number of modes: of ``q_j`` columns (0 without modes, and for recordings made before)."""
        n = 0
        while f"q_{n + 1}" in self._columns:
            n += 1
        return n

    def modal(self, name: str) -> np.ndarray:
        """The columns ``name_1 … name_N`` of ``q``, ``q_dot`` or ``q_force`` as one (steps, modes) array."""
        return np.column_stack([self._columns[f"{name}_{j}"] for j in range(1, self.n_modes + 1)]) \
            if self.n_modes else np.empty((self.n_rows, 0))

    @property
    def n_rows(self) -> int:
        """Number of steps."""
        return len(next(iter(self._columns.values()))) if self._columns else 0

    def row(self, i: int) -> dict:
        """Step ``i`` (position in the table, not the step index) as a ``{field: value}`` dict."""
        return {k: v[i].item() for k, v in self._columns.items()}

    def index_of_step(self, step: int) -> int:
        """Row of solver step index ``step`` (``KeyError`` if it was not recorded)."""
        rows = np.flatnonzero(self._columns["step"] == step)
        if rows.size == 0:
            raise KeyError(f"step {step} is not in the recording")
        return int(rows[0])

    def to_structured(self) -> np.ndarray:
        """The table as one numpy structured array (one record per step)."""
        arr = np.empty(self.n_rows, dtype=[(k, v.dtype) for k, v in self._columns.items()])
        for k, v in self._columns.items():
            arr[k] = v
        return arr

    def __repr__(self) -> str:
        """The number of steps and the column names."""
        return f"StepTable({self.n_rows} steps: {', '.join(self._columns)})"


@dataclass(frozen=True)
class WakeSnapshot:
    """One ``/wake`` message: free vortices (inertial frame) and the deformed camber line.

    Attributes
    ----------
    step : int
        The solver step.
    t : float
        The time [time].
    x, z : ndarray
        Vortex positions [length].
    gamma : ndarray
        Strengths [length²/time], clockwise positive.
    kind : ndarray of int8
        0 TEV, 1 LEV.
    age, birth : ndarray
        [time].
    camber_x, camber_z : ndarray
        The camber line at the chord nodes, LE first [length].
    hinge : tuple of float or None
        ``(x, z)``, or None.
    flap_x, flap_z : ndarray
        The hinge then the nodes aft of it (empty if no flap).
    gust_x, gust_w : ndarray
        The frozen gust field's points, inertial X increasing [length], and the gust there
        [length/time], positive up (empty in still air, and for recordings made before snapshots
        carried the gust).
    gust_upstream : float
        The gust upstream of the first point (the newest input) [length/time].
    """

    step: int
    t: float
    x: np.ndarray
    z: np.ndarray
    gamma: np.ndarray
    kind: np.ndarray
    age: np.ndarray
    birth: np.ndarray
    camber_x: np.ndarray
    camber_z: np.ndarray
    hinge: tuple[float, float] | None
    flap_x: np.ndarray
    flap_z: np.ndarray
    gust_x: np.ndarray = field(default_factory=lambda: np.zeros(0))
    gust_w: np.ndarray = field(default_factory=lambda: np.zeros(0))
    gust_upstream: float = 0.0

    def gust_at(self, x) -> np.ndarray:
        """The gust's vertical velocity at inertial abscissae ``x``, as the solver saw it.

        The solver's own rule (:meth:`ldvm_cosim.aero.gust.GustHistory.velocity_at`): the
        shape-preserving cubic Hermite interpolant of the points, their last value downstream of
        them, ``gust_upstream`` upstream of them.

        Parameters
        ----------
        x : array_like
            Inertial X [length].

        Returns
        -------
        ndarray
            w_g [length/time], positive up; zeros when the snapshot has no gust field.
        """
        x = np.asarray(x, dtype=np.float64)
        if self.gust_x.size == 0:
            return np.zeros_like(x)
        from ..aero.gust import GustHistory

        n = self.gust_x.shape[0]  # (the points' times are not recorded: the field does not depend on them)
        history = GustHistory(np.zeros(n), self.gust_x[::-1].copy(), self.gust_w[::-1].copy(),
                              float(self.gust_upstream), True)
        return history.velocity_at(x)

    def __len__(self) -> int:
        """Number of free vortices."""
        return int(self.x.shape[0])

    @property
    def is_lev(self) -> np.ndarray:
        """Mask of the LEVs."""
        return self.kind == 1

    @property
    def is_tev(self) -> np.ndarray:
        """Mask of the TEVs."""
        return self.kind == 0


class Snapshots(Sequence):
    """The wake snapshots in step order, with look-up by step index or by time.

    Parameters
    ----------
    items : list of WakeSnapshot
        The snapshots, in step order.

    Attributes
    ----------
    steps : ndarray of int64
        Their solver steps.
    times : ndarray of float64
        Their times.
    """

    def __init__(self, items: list[WakeSnapshot]):
        self._items = items
        self.steps = np.array([s.step for s in items], dtype=np.int64)
        self.times = np.array([s.t for s in items], dtype=np.float64)

    def __getitem__(self, i):
        """Snapshot (or slice of them) ``i``."""
        return self._items[i]

    def __len__(self) -> int:
        """Number of snapshots."""
        return len(self._items)

    def at_step(self, step: int) -> WakeSnapshot:
        """The snapshot taken at solver step ``step`` (``KeyError`` if there is none)."""
        idx = np.flatnonzero(self.steps == step)
        if idx.size == 0:
            raise KeyError(f"no snapshot at step {step} (snapshots at steps {self.steps.tolist()[:10]}...)")
        return self._items[int(idx[0])]

    def at_time(self, t: float) -> WakeSnapshot:
        """The latest snapshot taken at or before time ``t`` (within 1e-9 relative round-off).

        ``KeyError`` if there is none.
        """
        tol = 1e-9 * max(1.0, abs(float(t)))
        i = int(np.searchsorted(self.times, float(t) + tol, side="right")) - 1
        if i < 0:
            raise KeyError(f"no snapshot at or before t = {t}")
        return self._items[i]

    def __repr__(self) -> str:
        """The number of snapshots and their first steps."""
        return f"Snapshots({len(self)} at steps {self.steps.tolist()[:6]}{'...' if len(self) > 6 else ''})"


@dataclass(frozen=True)
class Recording:
    """A recording read back into memory (see the module docstring).

    Attributes
    ----------
    path : Path
        The file.
    steps : StepTable
        The ``/step`` columns.
    snapshots : Snapshots
        The ``/wake`` snapshots.
    config_dict : dict
        The plain dict the run's ``SolverConfig`` came from.
    metadata : dict
        ``{record name: {key: value}}``.
    attachments : dict
        ``{name: bytes}``.
    complete : bool
        False if the file had no footer (a killed writer).
    stop_reason : str
        Why reading stopped.
    """

    path: Path
    steps: StepTable
    snapshots: Snapshots
    config_dict: dict
    metadata: dict
    attachments: dict
    complete: bool
    stop_reason: str

    @property
    def config(self):
        """The run's ``SolverConfig``."""
        from ..aero.config import SolverConfig

        return SolverConfig.from_dict(self.config_dict)

    @property
    def version(self) -> str | None:
        """The ldvm-cosim version that wrote the file (None if not recorded)."""
        return self.metadata.get(md.SOFTWARE_RECORD, {}).get("version")

    @property
    def case_file(self) -> tuple[str, bytes] | None:
        """The first attachment ``(name, bytes)`` (the case file), or None."""
        for name, data in self.attachments.items():
            return name, data
        return None

    def snapshot(self, step: int | None = None, t: float | None = None) -> WakeSnapshot:
        """``snapshots.at_step(step)`` or ``snapshots.at_time(t)`` (give exactly one).

        Raises ``ValueError`` unless exactly one is given, ``KeyError`` if there is no such snapshot.
        """
        if (step is None) == (t is None):
            raise ValueError("give exactly one of step= or t=")
        return self.snapshots.at_step(step) if step is not None else self.snapshots.at_time(t)


def _message_class(schema, cache: dict):
    """The protobuf class of an MCAP ``schema`` (its own file descriptor set), cached by schema id."""
    if schema.id not in cache:
        fds = descriptor_pb2.FileDescriptorSet.FromString(schema.data)
        pool = descriptor_pool.DescriptorPool()
        for fdp in fds.file:
            pool.Add(fdp)
        cache[schema.id] = message_factory.GetMessageClass(pool.FindMessageTypeByName(schema.name))
    return cache[schema.id]


def _is_repeated(field) -> bool:
    """Whether a protobuf field is repeated (``is_repeated`` in protobuf 6 and later, ``label`` before)."""
    rep = getattr(field, "is_repeated", None)
    return bool(rep) if rep is not None else field.label == FieldDescriptor.LABEL_REPEATED


def _decode_steps(cls, payloads: list[bytes]) -> StepTable:
    """The :class:`StepTable` of the ``Step`` messages ``payloads``.

    One column per scalar field of ``cls``; a repeated field ``name`` (the modal ``q``, ``q_dot``,
    ``q_force``) gives the columns ``name_1 … name_N``, one per entry, and none when it is empty in
    every message.

    Raises
    ------
    ValueError
        If a repeated field has not the same number of entries in every message.
    """
    fields = cls.DESCRIPTOR.fields
    names = [f.name for f in fields]
    repeated = {f.name for f in fields if _is_repeated(f)}
    values = {n: [] for n in names}
    appenders = [(n, values[n].append, n in repeated) for n in names]
    for data in payloads:
        m = cls.FromString(data)
        for n, append, rep in appenders:
            append(list(getattr(m, n)) if rep else getattr(m, n))
    columns = {}
    for f in fields:
        if f.name not in repeated:
            columns[f.name] = np.array(values[f.name], dtype=_dtype(f))
            continue
        widths = {len(v) for v in values[f.name]}
        if len(widths) > 1:
            raise ValueError(f"recording: the step field {f.name!r} has {sorted(widths)} entries in different steps "
                             f"(one per mode: the same in every step)")
        table = np.array(values[f.name], dtype=_dtype(f)).reshape(len(payloads), -1) if payloads else np.empty((0, 0))
        for j in range(table.shape[1]):
            columns[f"{f.name}_{j + 1}"] = np.ascontiguousarray(table[:, j])
    return StepTable(columns)


def _decode_snapshot(m) -> WakeSnapshot:
    """The :class:`WakeSnapshot` of a decoded ``/wake`` message."""
    def arr(name):
        """The repeated field ``name`` as float64."""
        return np.array(getattr(m, name), dtype=np.float64)

    return WakeSnapshot(
        step=int(m.step), t=float(m.t), x=arr("x"), z=arr("z"), gamma=arr("gamma"),
        kind=np.array(m.kind, dtype=np.int8), age=arr("age"), birth=arr("birth"),
        camber_x=arr("camber_x"), camber_z=arr("camber_z"),
        hinge=(float(m.hinge_x), float(m.hinge_z)) if m.has_hinge else None,
        flap_x=arr("flap_x"), flap_z=arr("flap_z"),
        **_gust_fields(m),
    )


def _gust_fields(m) -> dict:
    """The gust field of a decoded ``/wake`` message; nothing if its schema predates it."""
    names = m.DESCRIPTOR.fields_by_name
    if "gust_x" not in names:
        return {}
    return {"gust_x": np.array(m.gust_x, dtype=np.float64), "gust_w": np.array(m.gust_w, dtype=np.float64),
            "gust_upstream": float(m.gust_upstream)}


def read_recording(path, strict: bool = True) -> Recording:
    """Read the recording at ``path`` into memory.

    Messages are decoded with the schema stored in the file itself.

    Parameters
    ----------
    path : str or Path
        The MCAP file.
    strict : bool, optional
        True refuses a file without a footer; with False everything readable up to the break is
        returned (``rec.complete`` is False).

    Returns
    -------
    Recording
        The recording.

    Raises
    ------
    IncompleteRecordingError
        With ``strict`` when the file has no footer.
    """
    path = Path(path)
    res = scan(path)
    if strict and not res.complete:
        raise IncompleteRecordingError(
            f"{path}: incomplete recording ({res.stop_reason}); read it with strict=False or rebuild "
            f"it with ldvm_cosim.recording.recover(src, dst)"
        )
    meta = {m.name: dict(m.metadata) for m in res.metadata}
    topic_of = {cid: ch.topic for cid, ch in res.channels.items()}
    step_topic = meta.get(md.SOFTWARE_RECORD, {}).get("step_topic", md.STEP_TOPIC)
    wake_topic = meta.get(md.SOFTWARE_RECORD, {}).get("wake_topic", md.WAKE_TOPIC)
    classes: dict = {}
    step_cls = wake_cls = None
    step_payloads: list[bytes] = []
    snaps: list[WakeSnapshot] = []
    for msg in res.messages:
        topic = topic_of.get(msg.channel_id)
        if topic == step_topic:
            if step_cls is None:
                step_cls = _message_class(res.schemas[res.channels[msg.channel_id].schema_id], classes)
            step_payloads.append(msg.data)
        elif topic == wake_topic:
            if wake_cls is None:
                wake_cls = _message_class(res.schemas[res.channels[msg.channel_id].schema_id], classes)
            snaps.append(_decode_snapshot(wake_cls.FromString(msg.data)))
    if step_cls is None:  # no step written (or none survived): empty columns of the package schema
        from .schema import STEP_TYPE, message_classes

        step_cls = message_classes()[STEP_TYPE]
    config_dict = json.loads(meta[md.CONFIG_RECORD]["json"]) if md.CONFIG_RECORD in meta else {}
    return Recording(
        path=path,
        steps=_decode_steps(step_cls, step_payloads),
        snapshots=Snapshots(snaps),
        config_dict=config_dict,
        metadata=meta,
        attachments={a.name: a.data for a in res.attachments},
        complete=res.complete,
        stop_reason=res.stop_reason,
    )
