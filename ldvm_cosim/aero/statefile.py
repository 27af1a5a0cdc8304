"""Byte form of a solver state: a versioned header (JSON) followed by raw little-endian arrays.

Layout: ``MAGIC`` (8 bytes), header length (uint32 LE), UTF-8 JSON header, then each array's bytes
in header order. The header holds the configuration (so that a state is never loaded into a solver
of another configuration), the scalar fields (floats written with ``repr``, which round-trips
exactly) and each array's name, dtype and length. Nothing here depends on the time of day or the
machine, so equal states give equal bytes.
"""

from __future__ import annotations

import json
import struct

import numpy as np

__all__ = ["pack", "unpack", "MAGIC"]

MAGIC = b"LDVMST01"


def pack(config: dict, scalars: dict, arrays: dict) -> bytes:
    specs, blobs = [], []
    for name, arr in arrays.items():
        a = np.ascontiguousarray(arr)
        if a.dtype.itemsize > 1:
            a = a.astype(a.dtype.newbyteorder("<"), copy=False)
        specs.append([name, a.dtype.str, int(a.size)])
        blobs.append(a.tobytes())
    header = json.dumps({"config": config, "scalars": scalars, "arrays": specs}, sort_keys=True).encode()
    return MAGIC + struct.pack("<I", len(header)) + header + b"".join(blobs)


def unpack(blob: bytes) -> tuple[dict, dict, dict]:
    if not isinstance(blob, (bytes, bytearray, memoryview)):
        raise ValueError(f"state: expected bytes, got {type(blob).__name__}")
    blob = bytes(blob)
    if len(blob) < 12 or blob[:8] != MAGIC:
        raise ValueError("state: not an ldvm-cosim solver state (bad magic)")
    (n,) = struct.unpack("<I", blob[8:12])
    try:
        header = json.loads(blob[12 : 12 + n].decode())
    except (UnicodeDecodeError, json.JSONDecodeError) as exc:
        raise ValueError(f"state: corrupt header ({exc})") from None
    pos = 12 + n
    arrays = {}
    for name, dtype, size in header["arrays"]:
        dt = np.dtype(dtype)
        nbytes = dt.itemsize * size
        if pos + nbytes > len(blob):
            raise ValueError(f"state: truncated (array {name!r})")
        arrays[name] = np.frombuffer(blob, dtype=dt, count=size, offset=pos).astype(dt.newbyteorder("="))
        pos += nbytes
    if pos != len(blob):
        raise ValueError("state: trailing bytes after the last array")
    return header["config"], header["scalars"], arrays
