"""Rebuild a complete, indexed MCAP file from one whose writer was killed.

``recover(src, dst)`` scans ``src`` front to back (:mod:`ldvm_cosim.recording.scan`), keeps every
record that is whole — header, metadata, attachments, schemas, channels, and the messages of every
chunk that decompresses and passes its CRC — and writes them to ``dst`` with a fresh summary, chunk
and message indexes, statistics and footer. A recorder writes its header records when it opens and
flushes a chunk after each wake snapshot and every ``flush_every`` steps or ``flush_seconds``, so
the result holds every step up to the last flush that reached the OS. Running it on a complete
file gives an equivalent complete file. The output is deterministic (same input, same bytes).

Command line: ``python -m ldvm_cosim.recording.recover SRC DST``.
"""

from __future__ import annotations

import sys
from dataclasses import dataclass
from pathlib import Path

from mcap.writer import CompressionType, Writer

from .scan import scan

__all__ = ["recover", "RecoveryReport"]


@dataclass(frozen=True)
class RecoveryReport:
    """What ``recover`` kept: counts per topic, whether ``src`` was already whole, and why it stopped.

    Attributes
    ----------
    src, dst : Path
        The files.
    source_complete : bool
        Whether ``src`` was already whole.
    stop_reason : str
        Why the scan of ``src`` stopped (empty if complete).
    messages : int
        Messages written.
    messages_per_topic : dict
        ``{topic: count}``.
    metadata, attachments : int
        Metadata and attachment records written.
    """

    src: Path
    dst: Path
    source_complete: bool
    stop_reason: str
    messages: int
    messages_per_topic: dict
    metadata: int
    attachments: int


def recover(src, dst, *, chunk_size: int = 4 * 1024 * 1024) -> RecoveryReport:
    """Write to ``dst`` a complete, indexed copy of everything readable in ``src``; returns a report.

    Parameters
    ----------
    src : str or Path
        The (possibly damaged) recording.
    dst : str or Path
        Where to write; must differ from ``src``.
    chunk_size : int, optional
        The chunk size of the copy [bytes].

    Returns
    -------
    RecoveryReport
        What was kept.

    Raises
    ------
    ValueError
        If ``src`` and ``dst`` are the same file, or ``src`` is not an MCAP file at all.
    """
    src, dst = Path(src), Path(dst)
    if src.resolve() == dst.resolve():
        raise ValueError("recover: src and dst must be different files")
    res = scan(src)
    dst.parent.mkdir(parents=True, exist_ok=True)
    counts: dict[str, int] = {}
    with open(dst, "wb") as f:
        w = Writer(f, chunk_size=chunk_size, compression=CompressionType.ZSTD)
        header = res.header
        w.start(profile=header.profile if header else "", library=header.library if header else "recovered")
        for m in res.metadata:
            w.add_metadata(m.name, dict(m.metadata))
        for a in res.attachments:
            w.add_attachment(create_time=a.create_time, log_time=a.log_time, name=a.name,
                             media_type=a.media_type, data=a.data)
        # Ids are re-numbered by the writer in order of registration: map the old ones.
        schema_ids = {old: w.register_schema(s.name, s.encoding, s.data) for old, s in sorted(res.schemas.items())}
        channel_ids = {}
        for old, ch in sorted(res.channels.items()):
            channel_ids[old] = w.register_channel(ch.topic, ch.message_encoding,
                                                  schema_ids.get(ch.schema_id, 0), dict(ch.metadata))
        for msg in res.messages:
            if msg.channel_id not in channel_ids:
                continue  # its channel record was lost with the chunk that declared it
            w.add_message(channel_ids[msg.channel_id], msg.log_time, msg.data, msg.publish_time, msg.sequence)
            topic = res.channels[msg.channel_id].topic
            counts[topic] = counts.get(topic, 0) + 1
        w.finish()
    return RecoveryReport(src=src, dst=dst, source_complete=res.complete, stop_reason=res.stop_reason,
                          messages=sum(counts.values()), messages_per_topic=counts,
                          metadata=len(res.metadata), attachments=len(res.attachments))


def main(argv: list[str] | None = None) -> int:
    """The command line ``python -m ldvm_cosim.recording.recover SRC DST``.

    Returns
    -------
    int
        0, or 2 on an error (printed to stderr).
    """
    import argparse

    parser = argparse.ArgumentParser(prog="python -m ldvm_cosim.recording.recover", description=__doc__.split("\n")[0])
    parser.add_argument("src", help="the damaged (or any) .mcap recording")
    parser.add_argument("dst", help="where to write the complete, indexed copy")
    args = parser.parse_args(argv)
    try:
        rep = recover(args.src, args.dst)
    except (ValueError, OSError) as exc:
        print(f"recover: error: {exc}", file=sys.stderr)
        return 2
    state = "complete" if rep.source_complete else f"incomplete: {rep.stop_reason}"
    per_topic = ", ".join(f"{t}: {n}" for t, n in sorted(rep.messages_per_topic.items()))
    print(f"{rep.src} ({state}) -> {rep.dst}: {rep.messages} messages ({per_topic})")
    return 0


if __name__ == "__main__":
    sys.exit(main())
