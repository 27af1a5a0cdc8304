"""The FMU state (fmi2GetFMUstate / fmi2SerializeFMUstate): the slave's values plus the solver's state.

An :class:`FmuState` is an immutable snapshot of one slave: every variable's value (inputs, outputs,
parameters), the slave's phase, start time and communication time, and the solver's whole state as
the bytes of ``AeroSolver.get_state()`` (``None`` before initialisation). Restoring it makes the next
``doStep`` bitwise identical to the one that followed the snapshot.

Byte form (``to_bytes`` / ``from_bytes``): ``MAGIC`` (8 bytes), header length (uint32 LE), a UTF-8
JSON header (format version, package version, variable names and values, phase, times), then the
solver blob. Values are matched by variable name when read, so a state stays readable by a build
that appended variables. Floats are written with ``repr`` by ``json`` and round-trip exactly (NaN
and infinities included, as JSON extensions).
"""

from __future__ import annotations

import json
import struct
from dataclasses import dataclass

from .variables import VARIABLES

__all__ = ["FmuState", "InvalidState", "MAGIC", "to_bytes", "from_bytes"]

MAGIC = b"LDVMFMU1"
FORMAT = 1


@dataclass(frozen=True)
class FmuState:
    """A snapshot of one slave (see the module docstring). ``values`` is in value-reference order."""

    values: tuple
    phase: str
    start_time: float
    time: float
    solver_blob: bytes | None
    config_error: str | None = None
    broken: str | None = None


@dataclass(frozen=True)
class InvalidState:
    """What deserialisation returns for bytes it cannot read (the slave must never raise)."""

    reason: str


def to_bytes(state: FmuState, package_version: str = "", *, variables=None, magic: bytes = MAGIC) -> bytes:
    """The byte form of ``state`` (see the module docstring). ``variables``: the FMU's variable
    table (default the aerofoil's); ``magic``: the 8-byte tag of the FMU's states."""
    variables = VARIABLES if variables is None else variables
    header = {
        "format": FORMAT,
        "ldvm_cosim": package_version,
        "names": [v.name for v in variables],
        "values": [_coerce(v, x) for v, x in zip(variables, state.values)],
        "phase": state.phase,
        "start_time": state.start_time,
        "time": state.time,
        "config_error": state.config_error,
        "broken": state.broken,
        "solver_bytes": 0 if state.solver_blob is None else len(state.solver_blob),
        "has_solver": state.solver_blob is not None,
    }
    head = json.dumps(header, allow_nan=True).encode("utf-8")
    return magic + struct.pack("<I", len(head)) + head + (state.solver_blob or b"")


def from_bytes(blob, *, variables=None, magic: bytes = MAGIC) -> FmuState:
    """Read bytes made by :func:`to_bytes` (with the same ``variables`` and ``magic``); raises
    ``ValueError`` saying what is wrong."""
    variables = VARIABLES if variables is None else variables
    try:
        blob = bytes(blob)
    except TypeError:
        raise ValueError(f"FMU state: expected bytes, got {type(blob).__name__}") from None
    if len(blob) < 12 or blob[:8] != magic:
        raise ValueError(f"FMU state: not a serialized ldvm-cosim FMU state of this model (bad magic, "
                         f"expected {magic!r})")
    (n,) = struct.unpack("<I", blob[8:12])
    if 12 + n > len(blob):
        raise ValueError("FMU state: truncated header")
    try:
        header = json.loads(blob[12 : 12 + n].decode("utf-8"))
    except (UnicodeDecodeError, json.JSONDecodeError) as exc:
        raise ValueError(f"FMU state: corrupt header ({exc})") from None
    if header.get("format") != FORMAT:
        raise ValueError(f"FMU state: format {header.get('format')!r}, this build reads format {FORMAT}")
    solver_blob = blob[12 + n :]
    if len(solver_blob) != header["solver_bytes"]:
        raise ValueError(f"FMU state: solver state is {len(solver_blob)} bytes, header says {header['solver_bytes']}")
    stored = dict(zip(header["names"], header["values"]))
    values = tuple(_coerce(v, stored[v.name]) if v.name in stored else v.start for v in variables)
    return FmuState(
        values=values,
        phase=str(header["phase"]),
        start_time=float(header["start_time"]),
        time=float(header["time"]),
        solver_blob=solver_blob if header["has_solver"] else None,
        config_error=header.get("config_error"),
        broken=header.get("broken"),
    )


def _coerce(var, value):
    if var.type == "Real":
        return float(value)
    if var.type == "Integer":
        return int(value)
    if var.type == "Boolean":
        return bool(value)
    return str(value)
