"""A front-to-back scan of an MCAP file that stops cleanly where the file stops being whole.

A recording whose writer was killed has a valid start, some whole chunks, perhaps half a chunk, and
no summary or footer. :func:`scan` reads top-level records one at a time, each only if all of its
bytes are there; a chunk is used only if it decompresses and its CRC matches. The records are
parsed with the ``mcap`` package's own record classes. Both the reader and ``recover`` use it, so
a complete file and a truncated one are read by the same code.
"""

from __future__ import annotations

import io
import struct
from dataclasses import dataclass, field

from mcap.data_stream import ReadDataStream
from mcap.opcode import Opcode
from mcap.records import Attachment, Channel, Chunk, Footer, Header, Message, Metadata, Schema
from mcap.stream_reader import breakup_chunk

__all__ = ["ScanResult", "scan", "MCAP_MAGIC"]

MCAP_MAGIC = b"\x89MCAP0\r\n"
_RECORD_HEAD = struct.Struct("<BQ")


@dataclass
class ScanResult:
    """Everything readable in a file, in file order (``messages`` as ``mcap.records.Message``).

    Attributes
    ----------
    header : Header or None
        The header record.
    schemas, channels : dict
        By id (the first of each id).
    messages : list of Message
        The messages of the whole chunks.
    metadata, attachments : list
        The metadata and attachment records (outside the summary).
    complete : bool
        A footer and the closing magic were found.
    stop_reason : str
        Why the scan ended before a footer (empty if complete).
    bytes_used : int
        Offset just past the last record that was read whole.
    """

    header: Header | None = None
    schemas: dict[int, Schema] = field(default_factory=dict)
    channels: dict[int, Channel] = field(default_factory=dict)
    messages: list[Message] = field(default_factory=list)
    metadata: list[Metadata] = field(default_factory=list)
    attachments: list[Attachment] = field(default_factory=list)
    complete: bool = False          # a footer and the closing magic were found
    stop_reason: str = ""           # why the scan ended before a footer (empty if complete)
    bytes_used: int = 0             # offset just past the last record that was read whole


def _parse(opcode: int, body: bytes):
    """The ``mcap`` record of ``opcode`` parsed from ``body``.

    None for records not needed (indexes, statistics, summary offsets).
    """
    stream = ReadDataStream(io.BytesIO(body))
    if opcode == Opcode.MESSAGE:
        return Message.read(stream, len(body))
    reader = {
        Opcode.HEADER: Header.read,
        Opcode.SCHEMA: Schema.read,
        Opcode.CHANNEL: Channel.read,
        Opcode.CHUNK: Chunk.read,
        Opcode.METADATA: Metadata.read,
        Opcode.ATTACHMENT: Attachment.read,
        Opcode.FOOTER: Footer.read,
    }.get(opcode)
    return reader(stream) if reader else None  # indexes, statistics, summary offsets: not needed


def _take(result: ScanResult, record, in_summary: bool) -> None:
    """Keep ``record`` in ``result``.

    Schemas and channels always; messages, metadata and attachments only outside the summary.
    """
    if isinstance(record, Schema):
        result.schemas.setdefault(record.id, record)
    elif isinstance(record, Channel):
        result.channels.setdefault(record.id, record)
    elif isinstance(record, Message) and not in_summary:
        result.messages.append(record)
    elif isinstance(record, Metadata) and not in_summary:
        result.metadata.append(record)
    elif isinstance(record, Attachment) and not in_summary:
        result.attachments.append(record)


def scan(path) -> ScanResult:
    """Read every whole record of the MCAP file at ``path`` (see the module docstring).

    Parameters
    ----------
    path : str or Path
        The file.

    Returns
    -------
    ScanResult
        Everything readable, and why the scan stopped.

    Raises
    ------
    ValueError
        If the file does not even start like an MCAP file.
    """
    with open(path, "rb") as f:
        data = f.read()
    if not data.startswith(MCAP_MAGIC):
        raise ValueError(f"{path}: not an MCAP file (bad magic)")
    result = ScanResult()
    pos = len(MCAP_MAGIC)
    in_summary = False
    while True:
        if pos + _RECORD_HEAD.size > len(data):
            result.stop_reason = "file ends before the footer"
            break
        opcode, length = _RECORD_HEAD.unpack_from(data, pos)
        start = pos + _RECORD_HEAD.size
        if start + length > len(data):
            result.stop_reason = f"record (opcode 0x{opcode:02x}) at byte {pos} is cut short"
            break
        body = data[start:start + length]
        try:
            record = _parse(opcode, body)
            if isinstance(record, Chunk):
                inner = breakup_chunk(record, validate_crc=True)
            else:
                inner = None
        except Exception as exc:  # corrupt or cut-off record: everything before it is still good
            result.stop_reason = f"record (opcode 0x{opcode:02x}) at byte {pos} is unreadable: {exc}"
            break
        pos = start + length
        result.bytes_used = pos
        if opcode == Opcode.DATA_END:
            in_summary = True
        if isinstance(record, Header):
            result.header = record
        elif isinstance(record, Footer):
            result.complete = data[pos:pos + len(MCAP_MAGIC)] == MCAP_MAGIC
            if not result.complete:
                result.stop_reason = "footer not followed by the closing magic"
            break
        elif inner is not None:
            for r in inner:
                _take(result, r, in_summary)
        elif record is not None:
            _take(result, record, in_summary)
    return result
