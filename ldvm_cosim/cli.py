"""The ``ldvm-cosim`` command line: one subcommand per main job (see ``ldvm_cosim.commands``)."""

from __future__ import annotations

import argparse
import importlib
import sys

# One module per subcommand; each exposes register(subparsers).
COMMAND_MODULES = (
    "ldvm_cosim.commands.run",
    "ldvm_cosim.commands.demo",
    "ldvm_cosim.commands.view",
    "ldvm_cosim.commands.validate",
    "ldvm_cosim.commands.fmu",
    "ldvm_cosim.commands.sweep",
    "ldvm_cosim.commands.study",
    "ldvm_cosim.commands.flutter",
    "ldvm_cosim.commands.gust",
    "ldvm_cosim.commands.cache",
)


def build_parser() -> argparse.ArgumentParser:
    """The ``ldvm-cosim`` argument parser, with every subcommand of :data:`COMMAND_MODULES` registered.

    Returns
    -------
    argparse.ArgumentParser
        The parser.
    """
    from . import __version__

    parser = argparse.ArgumentParser(
        prog="ldvm-cosim",
        description="LDVM unsteady aerofoil aerodynamics with a trailing-edge flap, as a co-simulation component.",
    )
    parser.add_argument("--version", action="version", version=f"ldvm-cosim {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    for name in COMMAND_MODULES:
        importlib.import_module(name).register(sub)
    return parser


def main(argv: list[str] | None = None) -> int:
    """Run the command line.

    Parameters
    ----------
    argv : list of str, optional
        The arguments (default ``sys.argv[1:]``).

    Returns
    -------
    int
        The exit code: the subcommand's, or 2 without a subcommand or on bad input (``ValueError``,
        ``FileNotFoundError``: a clear message on stderr, no traceback).
    """
    parser = build_parser()
    args = parser.parse_args(argv)
    if not getattr(args, "func", None):
        parser.print_help()
        return 2
    try:
        return int(args.func(args) or 0)
    except (ValueError, FileNotFoundError) as exc:  # bad input: a clear message, no traceback
        print(f"ldvm-cosim {args.command}: error: {exc}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
