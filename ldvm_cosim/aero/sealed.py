"""A checked frame for state bytes: magic, format, digest kind, length and a BLAKE2b digest.

Both the solver's state (:mod:`.statefile`) and the FMU's (:mod:`ldvm_cosim.fmu.fmustate`) are
sealed this way, so that corrupted bytes (a flipped, lost or added byte anywhere) are refused with
a message instead of being restored with wrong values.

======  ====  ===========================================================================
offset  size  content
======  ====  ===========================================================================
0       8     magic: the kind of state (``LDVMST02`` a solver, ``LDVMFMU1`` an aerofoil FMU, ...)
8       2     frame format, uint16 LE: ``FORMAT`` = 2
10      2     digest kind, uint16 LE: 1 = BLAKE2b with a 16-byte digest
12      8     payload length in bytes, uint64 LE
20      16    ``blake2b(bytes[0:20] + payload, digest_size=16)``: covers the frame and the payload
36      ...   the payload
======  ====  ===========================================================================

The digest is checked before the payload is looked at.
"""

from __future__ import annotations

import hashlib
import struct

__all__ = ["seal", "unseal", "FORMAT", "FRAME_SIZE"]

FORMAT = 2
DIGEST_BLAKE2B_16 = 1
_FRAME = struct.Struct("<HHQ")  # format, digest kind, payload length (after the 8-byte magic)
_DIGEST_SIZE = 16
FRAME_SIZE = 8 + _FRAME.size + _DIGEST_SIZE  # 36 bytes before the payload


def _digest(head20: bytes, payload: bytes) -> bytes:
    """The 16-byte BLAKE2b digest of the 20-byte frame head followed by the payload."""
    h = hashlib.blake2b(digest_size=_DIGEST_SIZE)
    h.update(head20)
    h.update(payload)
    return h.digest()


def seal(magic: bytes, payload: bytes) -> bytes:
    """``payload`` in a frame tagged ``magic``.

    Parameters
    ----------
    magic : bytes
        8 bytes naming the kind of state (``LDVMST02`` a solver, ``LDVMFMU1`` an aerofoil FMU, ...).
    payload : bytes
        The state's bytes.

    Returns
    -------
    bytes
        The 36-byte frame (magic, format, digest kind, length, digest) followed by the payload.

    Raises
    ------
    ValueError
        If ``magic`` is not 8 bytes long.
    """
    if len(magic) != 8:
        raise ValueError(f"seal: magic = {magic!r}: must be 8 bytes")
    head20 = magic + _FRAME.pack(FORMAT, DIGEST_BLAKE2B_16, len(payload))
    return head20 + _digest(head20, payload) + payload


def unseal(blob: bytes, magic: bytes, what: str) -> bytes:
    """The payload of a frame made by :func:`seal` with ``magic``, after checking it.

    Parameters
    ----------
    blob : bytes
        The sealed bytes.
    magic : bytes
        The 8-byte magic expected.
    what : str
        The start of every error message (what is being restored).

    Returns
    -------
    bytes
        The payload.

    Raises
    ------
    ValueError
        Starting with ``what`` and saying what is wrong: a bad magic, a truncated frame, another
        format, an unknown digest kind, a payload length other than the frame's, or a digest mismatch
        (corrupted bytes). The magic, the format, the length and the digest are checked, in that order.
    """
    if len(blob) < 8 or blob[:8] != magic:
        raise ValueError(f"{what}: bad magic (expected {magic!r}): not this kind of state")
    if len(blob) < FRAME_SIZE:
        raise ValueError(f"{what}: truncated frame ({len(blob)} bytes, the frame alone is {FRAME_SIZE})")
    version, kind, length = _FRAME.unpack_from(blob, 8)
    if version != FORMAT:
        raise ValueError(f"{what}: format {version}, this build reads format {FORMAT}")
    if kind != DIGEST_BLAKE2B_16:
        raise ValueError(f"{what}: unknown digest kind {kind} (this build knows {DIGEST_BLAKE2B_16}: BLAKE2b-128)")
    payload = blob[FRAME_SIZE:]
    if len(payload) != length:
        raise ValueError(f"{what}: payload is {len(payload)} bytes, the frame says {length} (truncated or extended)")
    if _digest(blob[:20], payload) != blob[20:FRAME_SIZE]:
        raise ValueError(f"{what}: checksum mismatch (BLAKE2b-128): the bytes are corrupted")
    return payload
