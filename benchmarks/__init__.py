"""The benchmark suite: ``python benchmarks/run.py`` (not part of the installed package).

:mod:`.run` is the driver, :mod:`.sections` holds one module per section of ``RESULTS.md``,
:mod:`.workloads` and :mod:`.measure` what the sections share, and :mod:`.markdown` renders the page.
"""
