#!/usr/bin/env python3
"""Check where ``ldvm_cosim`` is imported from, and that running it writes nothing into the install.

    installed_files.py editable            the package must come from this checkout
    installed_files.py installed LISTING   the package must come from site-packages. The first call
                                           stores its file listing in LISTING; the second (after a
                                           run) fails if any file was added or changed since, and
                                           lists the files pip's RECORD does not know (a previous
                                           release's leftovers, which pip's uninstall does not remove)
"""

import hashlib
import importlib.metadata as md
import json
import sys
from pathlib import Path


def _listing(folder: Path) -> dict[str, str]:
    return {str(p): hashlib.sha256(p.read_bytes()).hexdigest() for p in sorted(folder.rglob("*")) if p.is_file()}


def main(mode: str, listing: str | None = None) -> int:
    import ldvm_cosim

    if ldvm_cosim.__file__ is None:
        print(f"ldvm_cosim is a namespace package ({list(ldvm_cosim.__path__)}): a stale folder shadows it")
        return 1
    where = Path(ldvm_cosim.__file__).resolve().parent
    checkout = Path(__file__).resolve().parent.parent / "ldvm_cosim"
    if mode == "editable":
        ok = where == checkout
        print(f"ldvm_cosim from {where}: {'the checkout' if ok else 'NOT the checkout ' + str(checkout)}")
        return 0 if ok else 1
    if where == checkout:
        print(f"ldvm_cosim from the checkout {where}, not from an install")
        return 1
    now = _listing(where)
    store = Path(listing)
    if not store.exists():
        store.write_text(json.dumps(now))
        return 0
    before = json.loads(store.read_text())
    store.unlink()
    written = sorted(p for p in now if before.get(p) != now[p])
    dist = md.distribution("ldvm-cosim")
    recorded = {str(Path(dist.locate_file(f)).resolve()) for f in dist.files or []}
    unknown = sorted(p for p in now if p not in recorded)
    print(f"ldvm_cosim from {where}: {len(now)} files; written by the run: {len(written)}; "
          f"not in pip's RECORD: {len(unknown)}")
    for p in written[:20]:
        print(f"  written by the run: {p}")
    for p in unknown[:20]:
        print(f"  not in RECORD (left by an earlier install): {p}")
    return 1 if written else 0


if __name__ == "__main__":
    sys.exit(main(*sys.argv[1:]))
