"""``ldvm-cosim view RUN.mcap`` — replay a recording in Rerun.

* ``ldvm-cosim view run.mcap`` starts a Rerun viewer (or uses the one already running on the default
  port) and replays the run with the default layout;
* ``ldvm-cosim view run.mcap --save run.rrd`` writes a Rerun file instead, for a headless machine
  (open it later with ``rerun run.rrd``);
* ``--connect URL`` sends to a running viewer at a gRPC URL (``rerun+http://HOST:9876/proxy``).

A recording whose writer was killed is replayed up to where it breaks (with a warning); rebuild a
whole file with ``python -m ldvm_cosim.recording.recover SRC DST``. Needs ``rerun-sdk`` 0.41
(``pip install 'ldvm-cosim[view]'``).
"""

from __future__ import annotations

import sys
from pathlib import Path

__all__ = ["register", "run"]


def register(subparsers) -> None:
    """Add the ``view`` subcommand to ``subparsers``.

    Parameters
    ----------
    subparsers : argparse subparsers
        The ``ldvm-cosim`` subcommands.
    """
    p = subparsers.add_parser(
        "view",
        help="replay a recording (.mcap) in Rerun",
        description="Replay a recording in Rerun: foil and flap, the wake in a frame following the foil, "
        "loads, LESP and inputs against time, with the default layout. Without --save or --connect, "
        "a viewer is started.",
    )
    p.add_argument("recording", help="the run's .mcap file")
    p.add_argument("--save", metavar="RUN.rrd", help="write a Rerun .rrd file instead of opening a viewer")
    p.add_argument("--connect", metavar="URL", help="send to a running Rerun viewer at this gRPC URL")
    p.set_defaults(func=run)


def run(args) -> int:
    """``ldvm-cosim view``: replay the recording into Rerun (a viewer, ``--save`` or ``--connect``).

    Parameters
    ----------
    args : argparse.Namespace
        ``recording``, ``save``, ``connect``.

    Returns
    -------
    int
        0, or 3 when rerun-sdk is not installed.

    Raises
    ------
    FileNotFoundError
        If there is no such recording.
    """
    path = Path(args.recording)
    if not path.is_file():
        raise FileNotFoundError(f"no such recording: {path}")
    try:
        import rerun  # noqa: F401
    except ImportError:
        print("ldvm-cosim view: rerun-sdk is not installed: pip install 'ldvm-cosim[view]'", file=sys.stderr)
        return 3
    from ..recording.replay import replay

    spawn = args.save is None and args.connect is None
    summary = replay(path, save=args.save, spawn=spawn, connect=args.connect)
    target = args.save or args.connect or "the Rerun viewer"
    print(f"{path}: {summary.steps} steps, {summary.snapshots} wake snapshots -> {target}")
    return 0
