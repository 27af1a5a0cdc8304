"""Subcommands of the ``ldvm-cosim`` command line, one module each.

Each module exposes ``register(subparsers)``, which adds its parser and sets ``func`` to a callable
``func(args) -> int`` (the exit code).
"""
