"""The sections of the benchmark page, in the order they run and appear.

Each section module has:

* ``NAME`` — its name for ``--only`` and the key of its stamp (when and how it was run);
* ``LABEL`` — the progress line printed while it runs; ``TITLE`` — its heading in RESULTS.md;
* ``measure(quick, results)`` — runs it and returns ``{key: data}`` (JSON-able) to be stored in
  RESULTS.json; ``results`` holds what was measured before it (or kept from the store), for a
  section that reads another's figure;
* ``describe(results)`` — its part of the page as blocks (paragraph strings,
  :class:`~benchmarks.markdown.Bullets`, :class:`~benchmarks.markdown.Table`), or None when its data
  is not in ``results``. The prose is the section's own; the page renders the blocks generically.
"""

from . import cold_start, fast, fmu, kernel, long_run, reference, steps, threads

SECTIONS = {m.NAME: m for m in (kernel, threads, steps, reference, cold_start, fmu, fast, long_run)}

__all__ = ["SECTIONS"]
