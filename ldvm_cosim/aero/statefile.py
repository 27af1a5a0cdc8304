"""Byte form of a solver state: a checked frame around a JSON header and raw little-endian arrays.

The frame is :mod:`.sealed`'s (magic ``MAGIC``, format, length, BLAKE2b digest), so corrupted bytes
are refused. Its payload: the header length (uint32 LE), the UTF-8 JSON header, then each array's
bytes in header order. The header holds the configuration (so that a state is never loaded into a
solver of another configuration), the scalar fields (floats written with ``repr``, which
round-trips exactly) and each array's name, dtype and length. Nothing here depends on the time of
day or the machine, so equal states give equal bytes.

States of format 1 (magic ``LDVMST01``: the same payload with no frame, written by ldvm-cosim 0.1)
are recognised and refused with a message saying so.
"""

from __future__ import annotations

import json
import struct

import numpy as np

from .sealed import seal, unseal

__all__ = ["pack", "unpack", "MAGIC"]

MAGIC = b"LDVMST02"
_MAGIC_FORMAT_1 = b"LDVMST01"


def pack(config: dict, scalars: dict, arrays: dict) -> bytes:
    """A state as sealed bytes: the JSON header and the arrays' little-endian bytes.

    Parameters
    ----------
    config : dict
        The configuration, as plain JSON data (a state is never loaded into a solver of another
        configuration).
    scalars : dict
        The scalar fields, as JSON data (floats are written with ``repr``, which round-trips exactly).
    arrays : dict of array_like
        The arrays by name, written in this order (multi-byte dtypes as little-endian).

    Returns
    -------
    bytes
        The sealed frame (magic ``MAGIC``) around the header length (uint32 LE), the UTF-8 JSON header
        (keys sorted) and the arrays' bytes. Equal states give equal bytes.
    """
    specs, blobs = [], []
    for name, arr in arrays.items():
        a = np.ascontiguousarray(arr)
        if a.dtype.itemsize > 1:
            a = a.astype(a.dtype.newbyteorder("<"), copy=False)
        specs.append([name, a.dtype.str, int(a.size)])
        blobs.append(a.tobytes())
    header = json.dumps({"config": config, "scalars": scalars, "arrays": specs}, sort_keys=True).encode()
    return seal(MAGIC, struct.pack("<I", len(header)) + header + b"".join(blobs))


def unpack(blob: bytes) -> tuple[dict, dict, dict]:
    """(configuration, scalars, arrays) of bytes made by :func:`pack`.

    Parameters
    ----------
    blob : bytes, bytearray or memoryview
        The state's bytes.

    Returns
    -------
    config, scalars : dict
        As given to :func:`pack`.
    arrays : dict of ndarray
        New arrays in native byte order, by name.

    Raises
    ------
    ValueError
        Saying what is wrong: not bytes, a format-1 state (``LDVMST01``, written by ldvm-cosim 0.1),
        a bad magic, a frame that fails :func:`~ldvm_cosim.aero.sealed.unseal`'s checks, a truncated or
        corrupt header, a truncated array, or trailing bytes after the last array.
    """
    if not isinstance(blob, (bytes, bytearray, memoryview)):
        raise ValueError(f"state: expected bytes, got {type(blob).__name__}")
    blob = bytes(blob)
    if blob[:8] == _MAGIC_FORMAT_1:
        raise ValueError("state: format 1 (written by ldvm-cosim 0.1, before state checksums); this version "
                         "reads format 2 only: make the state again with this version")
    if blob[:8] != MAGIC:
        raise ValueError("state: not an ldvm-cosim solver state (bad magic)")
    payload = unseal(blob, MAGIC, "state")
    if len(payload) < 4:
        raise ValueError("state: truncated header")
    (n,) = struct.unpack("<I", payload[:4])
    try:
        header = json.loads(payload[4 : 4 + n].decode())
        config, scalars, specs = header["config"], header["scalars"], header["arrays"]
    except (UnicodeDecodeError, json.JSONDecodeError, KeyError, TypeError) as exc:
        raise ValueError(f"state: corrupt header ({exc})") from None
    pos = 4 + n
    arrays = {}
    for name, dtype, size in specs:
        dt = np.dtype(dtype)
        nbytes = dt.itemsize * size
        if pos + nbytes > len(payload):
            raise ValueError(f"state: truncated (array {name!r})")
        arrays[name] = np.frombuffer(payload, dtype=dt, count=size, offset=pos).astype(dt.newbyteorder("="))
        pos += nbytes
    if pos != len(payload):
        raise ValueError("state: trailing bytes after the last array")
    return config, scalars, arrays
