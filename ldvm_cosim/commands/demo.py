"""``ldvm-cosim demo`` — the built-in case (a flapping foil with a flap), no file needed."""

from __future__ import annotations

from pathlib import Path

from ..case import demo_case_text, parse_case
from .run import add_run_options, run_case

DEFAULT_RECORDING = Path("recordings") / "runs" / "demo.mcap"


def register(sub) -> None:
    """Add the ``demo`` subcommand (the run options of ``ldvm-cosim run`` too) to ``sub``.

    Parameters
    ----------
    sub : argparse subparsers
        The ``ldvm-cosim`` subcommands.
    """
    p = sub.add_parser("demo", help="run the built-in demo case (heaving, pitching foil with a flap)",
                       description="Run the built-in demo: Anderson et al. case (0.75, 15 deg, 90 deg) at "
                                   "St = 0.27 with a 10 deg flap at 0.75c, LESP_crit 0.11. Records to "
                                   f"{DEFAULT_RECORDING} unless --record or --no-record is given.")
    add_run_options(p)
    p.add_argument("--no-record", action="store_true", help="do not record the run")
    p.add_argument("--print-case", action="store_true", help="print the demo case file and exit")
    p.set_defaults(func=_main)


def _main(args) -> int:
    """Print the demo case file (``--print-case``) or run it; the run's exit code.

    The run is recorded to ``DEFAULT_RECORDING`` unless ``--record`` or ``--no-record`` is given.
    """
    text = demo_case_text()
    if args.print_case:
        print(text)
        return 0
    case = parse_case(text, base=Path.cwd(), name="demo")
    if args.no_record:
        case.record_path = None
        args.record = None
    elif not args.record:
        case.record_path = DEFAULT_RECORDING
    return run_case(case, args)
