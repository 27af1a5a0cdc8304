"""The FMU state (fmi2GetFMUstate / fmi2SerializeFMUstate): the slave's values plus the solver's state.

An :class:`FmuState` is an immutable snapshot of one slave: every variable's value (inputs, outputs,
parameters), the slave's phase, start time and communication time, and the solver's whole state as
the bytes of ``AeroSolver.get_state()`` (``None`` before initialisation). Restoring it makes the next
``doStep`` bitwise identical to the one that followed the snapshot.

Byte form (``to_bytes`` / ``from_bytes``), format 2: the checked frame of
:mod:`ldvm_cosim.aero.sealed` (36 bytes), then the payload.

======  ====  ===========================================================================
offset  size  content
======  ====  ===========================================================================
0       8     ``MAGIC``: the model's tag (``LDVMFMU1`` for the aerofoil)
8       2     frame format, uint16 LE: ``FORMAT`` = 2
10      2     digest kind, uint16 LE: 1 = BLAKE2b with a 16-byte digest
12      8     payload length in bytes, uint64 LE
20      16    ``blake2b(bytes[0:20] + payload, digest_size=16)``: covers the frame and the payload
36      ...   payload: header length (uint32 LE), a UTF-8 JSON header (format, package version,
              variable names and values, phase, times), then the solver blob
======  ====  ===========================================================================

The digest is checked before anything is parsed, so a corrupted state (any flipped, lost or added
byte) is refused with a message instead of being restored with wrong values; format 1 (the same
payload straight after the magic, no digest) is recognised and refused with a message saying so.
Values are matched by variable name when read, so a state stays readable by a build that appended
variables. Floats are written with ``repr`` by ``json`` and round-trip exactly (NaN and infinities
included, as JSON extensions).
"""

from __future__ import annotations

import json
import struct
from dataclasses import dataclass

from ..aero import sealed
from .aero.variables import VARIABLES

__all__ = ["FmuState", "InvalidState", "MAGIC", "to_bytes", "from_bytes"]

MAGIC = b"LDVMFMU1"
FORMAT = sealed.FORMAT
FRAME_SIZE = sealed.FRAME_SIZE
DIGEST_BLAKE2B_16 = sealed.DIGEST_BLAKE2B_16


@dataclass(frozen=True)
class FmuState:
    """A snapshot of one slave (see the module docstring).

    Attributes
    ----------
    values : tuple
        Every variable's value, in value-reference order.
    phase : str
        The slave's phase.
    start_time : float
        The experiment's start time.
    time : float
        The communication time.
    solver_blob : bytes or None
        The bytes of ``AeroSolver.get_state()``; None before initialisation.
    config_error : str or None
        Why the configuration failed, if it did.
    broken : str or None
        Why the instance cannot step any more, if so.
    """

    values: tuple
    phase: str
    start_time: float
    time: float
    solver_blob: bytes | None
    config_error: str | None = None
    broken: str | None = None


@dataclass(frozen=True)
class InvalidState:
    """What deserialisation returns for bytes it cannot read (the slave must never raise).

    Attributes
    ----------
    reason : str
        What is wrong with the bytes.
    """

    reason: str


def to_bytes(state: FmuState, package_version: str = "", *, variables=None, magic: bytes = MAGIC) -> bytes:
    """The byte form of ``state`` (see the module docstring).

    Parameters
    ----------
    state : FmuState
        The snapshot.
    package_version : str, optional
        Written in the header.
    variables : sequence, optional
        The FMU's variable table (default the aerofoil's).
    magic : bytes, optional
        The 8-byte tag of the FMU's states.

    Returns
    -------
    bytes
        The sealed frame and payload.
    """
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
    payload = struct.pack("<I", len(head)) + head + (state.solver_blob or b"")
    return sealed.seal(magic, payload)


def _checked_payload(blob: bytes, magic: bytes) -> bytes:
    """The payload of a format-2 frame (:func:`~ldvm_cosim.aero.sealed.unseal`).

    Raises ``ValueError`` saying what is wrong (an older format is named as such).
    """
    if len(blob) < 12 or blob[:8] != magic:
        raise ValueError(f"FMU state: not a serialized ldvm-cosim FMU state of this model (bad magic, "
                         f"expected {magic!r})")
    if _looks_like_format_1(blob):
        raise ValueError(f"FMU state: format 1 (written by an ldvm-cosim before state checksums); this build "
                         f"reads format {FORMAT} only: make the state again with this build")
    return sealed.unseal(blob, magic, "FMU state")


def _looks_like_format_1(blob: bytes) -> bool:
    """True for format-1 bytes: the JSON header (``{"format": 1, ...``) straight after the magic."""
    if len(blob) < 13 or blob[12:13] != b"{":
        return False
    (n,) = struct.unpack_from("<I", blob, 8)
    head = blob[12 : 12 + n]
    return head.startswith(b'{"format": 1,') or head.startswith(b'{"format":1,')


def from_bytes(blob, *, variables=None, magic: bytes = MAGIC) -> FmuState:
    """Read bytes made by :func:`to_bytes` (with the same ``variables`` and ``magic``).

    Values are matched by variable name; a variable the state does not have takes its start value.

    Parameters
    ----------
    blob : bytes-like
        The serialized state.
    variables : sequence, optional
        The FMU's variable table (default the aerofoil's).
    magic : bytes, optional
        The 8-byte tag of the FMU's states.

    Returns
    -------
    FmuState
        The snapshot.

    Raises
    ------
    ValueError
        Saying what is wrong: not bytes, bad magic, format 1, a digest mismatch, a truncated or corrupt
        header, another header format, or a solver state of the wrong length.
    """
    variables = VARIABLES if variables is None else variables
    try:
        blob = bytes(blob)
    except TypeError:
        raise ValueError(f"FMU state: expected bytes, got {type(blob).__name__}") from None
    payload = _checked_payload(blob, magic)
    if len(payload) < 4:
        raise ValueError("FMU state: truncated header")
    (n,) = struct.unpack_from("<I", payload, 0)
    if 4 + n > len(payload):
        raise ValueError("FMU state: truncated header")
    try:
        header = json.loads(payload[4 : 4 + n].decode("utf-8"))
    except (UnicodeDecodeError, json.JSONDecodeError) as exc:
        raise ValueError(f"FMU state: corrupt header ({exc})") from None
    if not isinstance(header, dict) or header.get("format") != FORMAT:
        fmt = header.get("format") if isinstance(header, dict) else None
        raise ValueError(f"FMU state: header format {fmt!r}, this build reads format {FORMAT}")
    solver_blob = payload[4 + n :]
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
    """``value`` converted to the Python type of ``var`` (Real, Integer, Boolean, else str)."""
    if var.type == "Real":
        return float(value)
    if var.type == "Integer":
        return int(value)
    if var.type == "Boolean":
        return bool(value)
    return str(value)
