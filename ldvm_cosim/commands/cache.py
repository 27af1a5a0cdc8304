"""``ldvm-cosim cache`` — where the compiled solver is cached, and clearing it."""

from __future__ import annotations

import json


def register(sub) -> None:
    """Add the ``cache`` subcommand to ``sub``.

    Parameters
    ----------
    sub : argparse subparsers
        The ``ldvm-cosim`` subcommands.
    """
    p = sub.add_parser("cache", help="show or clear the compiled solver's cache (numba)",
                       description="Print the folder that holds numba's cache of the compiled solver "
                                   "(per user; see ldvm_cosim.aero.jit) with its size. --clear deletes it: "
                                   "the next run compiles again (about a minute). Clear it after editing a "
                                   "compiled module by hand.")
    p.add_argument("--clear", action="store_true", help="delete the cache")
    p.add_argument("--json", action="store_true", help="print a JSON object instead of text")
    p.set_defaults(func=_main)


def _main(args) -> int:
    """Print the cache folder with its size, or clear it (``--clear``), as text or JSON; exit code 0."""
    from ..aero.jit import cache_dir, clear_cache

    folder = cache_dir()
    if args.clear:
        folder, removed = clear_cache()
        info = {"folder": None if folder is None else str(folder), "removed_files": removed}
        text = (f"compiled cache: {folder}: {removed} files removed" if folder is not None
                else "compiled cache: this copy of the package keeps its cache in its own folders (a bundle)")
    else:
        files = [p for p in folder.rglob("*") if p.is_file()] if folder is not None and folder.is_dir() else []
        size = sum(p.stat().st_size for p in files)
        info = {"folder": None if folder is None else str(folder), "files": len(files), "bytes": size}
        text = (f"compiled cache: {folder} ({len(files)} files, {size / 1e6:.1f} MB)" if folder is not None
                else "compiled cache: this copy of the package keeps its cache in its own folders (a bundle)")
    print(json.dumps(info) if args.json else text)
    return 0
