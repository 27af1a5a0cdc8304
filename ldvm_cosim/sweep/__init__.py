"""Parameter sweeps: a sweep file (a base case and a grid), a runner (local processes or a dask
cluster), and a tidy results table.

::

    from ldvm_cosim.sweep import load_sweep, run_sweep, read_results
    spec = load_sweep("examples/sweeps/flap.toml")        # checks every point
    report = run_sweep(spec, "flap.results.csv")           # resumable: finished points are skipped
    table = read_results("flap.results.csv")
    table.where(status="ok", **{"solver.hinge": 0.7})["eta"]

The file format is in :mod:`ldvm_cosim.sweep.spec`, the columns in :mod:`ldvm_cosim.sweep.evaluate`.
Command line: ``ldvm-cosim sweep SWEEP.toml [--workers N] [--scheduler ADDR] [--out results.csv]``;
``--recheck N`` runs N finished points again and compares them bit for bit (:func:`recheck`).
``[run] replicas = N`` runs every point N times with tiny perturbations of the pitch amplitude and
records one row of replica means and spreads (:mod:`ldvm_cosim.sweep.replicas`).
"""

from .build import build_case
from .evaluate import SPIKE_LIMIT, evaluate_point
from .results import ResultsTable, ResultsWriter, default_results_path, parquet_available, read_results
from .recheck import RecheckReport, recheck
from .runner import SweepReport, run_sweep
from .spec import SweepPoint, SweepSpec, case_key, load_sweep, parse_sweep

__all__ = [
    "recheck",
    "RecheckReport",
    "SweepSpec",
    "SweepPoint",
    "SweepReport",
    "ResultsTable",
    "ResultsWriter",
    "load_sweep",
    "parse_sweep",
    "case_key",
    "build_case",
    "evaluate_point",
    "run_sweep",
    "read_results",
    "default_results_path",
    "parquet_available",
    "SPIKE_LIMIT",
]
