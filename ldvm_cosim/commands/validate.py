"""``ldvm-cosim validate`` — rerun the validation report (markdown page with figures)."""

from __future__ import annotations

import sys


def register(sub) -> None:
    """Add the ``validate`` subcommand to ``sub``.

    Parameters
    ----------
    sub : argparse subparsers
        The ``ldvm-cosim`` subcommands.
    """
    p = sub.add_parser("validate", help="rerun the validation report against Theodorsen, Wagner, Garrick",
                       description="Run the validation cases and write a markdown report with figures.")
    p.add_argument("--out", default="docs/validation", help="output folder (default: docs/validation)")
    p.add_argument("--quick", action="store_true",
                   help="skip the slowest cases (k = 0.1; the deformation cases at k = 1 only; "
                        "the LEV ensembles at two time steps instead of four)")
    p.set_defaults(func=_main)


def _main(args) -> int:
    """Write the validation report to ``--out`` (progress on stderr); exit code 0."""
    from ..validation.report import write_report

    path = write_report(args.out, quick=args.quick, log=lambda m: print(f"  {m}", file=sys.stderr, flush=True))
    print(f"validation report: {path}")
    return 0
