"""Run a sweep: skip the points already in the results table, run the rest, record each as it ends.

    from ldvm_cosim.sweep import load_sweep, run_sweep
    report = run_sweep(load_sweep("flap.toml"), "flap.results.csv", workers=2)
    report.table["eta"]

Local worker processes by default; a dask.distributed cluster when ``scheduler`` is an address
(or "local" for a LocalCluster on this machine). A point with ``[run] replicas = N`` is N runs
(one task each) that are combined into its one row when the last of them ends (:mod:`.replicas`).
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from pathlib import Path

from .replicas import run_cases
from .results import ResultsTable, ResultsWriter
from .spec import SweepSpec

__all__ = ["SweepReport", "run_sweep"]


@dataclass
class SweepReport:
    """What a sweep did: points in the file, already done before, run now, failed; wall time [s].

    Attributes
    ----------
    total : int
        Points in the sweep file.
    skipped : int
        Points already in the table.
    ran : int
        Points run now.
    failed : int
        Points run now whose row has a status other than ``ok``.
    wall_s : float
        Wall time of the call [s].
    path : Path
        The results table.
    table : ResultsTable
        The table after the run.
    runner : str
        The runner used (``local process`` or ``dask (<scheduler>)``).
    """

    total: int
    skipped: int
    ran: int
    failed: int
    wall_s: float
    path: Path
    table: ResultsTable
    runner: str

    def summary(self) -> str:
        """A one-line summary of the sweep."""
        return (f"{self.total} points: {self.skipped} already in {self.path}, {self.ran} run "
                f"({self.failed} failed) in {self.wall_s:.1f} s with the {self.runner} runner")


def run_sweep(spec: SweepSpec, out: str | Path, workers: int | None = None, scheduler: str | None = None,
              progress: bool = True, limit: int | None = None) -> SweepReport:
    """Run the points of ``spec`` not yet in the table ``out`` (``.csv`` or ``.parquet``).

    Finished rows are on disk as soon as they end, so an interrupted sweep resumes where it stopped.

    Parameters
    ----------
    spec : SweepSpec
        The sweep.
    out : str or Path
        The results table (made if absent).
    workers : int, optional
        Local processes (default: all cores).
    scheduler : str, optional
        The address of a dask cluster, or "local" for a LocalCluster on this machine.
    progress : bool, optional
        Show a progress bar (one tick per run, replicas included).
    limit : int, optional
        Run at most that many of the missing points (a trial run).

    Returns
    -------
    SweepReport
        What was done, with the table.
    """
    out = Path(out)
    t0 = time.perf_counter()
    with ResultsWriter(out) as writer:
        todo = [p for p in spec.points if p.key not in writer.done_keys]
        skipped = len(spec.points) - len(todo)
        if limit is not None:
            todo = todo[: max(0, int(limit))]
        failed = 0
        bar = None
        if progress and todo:
            from tqdm import tqdm

            bar = tqdm(total=sum(p.n_runs for p in todo), unit="run", desc=spec.name, dynamic_ncols=True)

        def on_result(row: dict) -> None:
            """Write a row and count it if it failed."""
            nonlocal failed
            writer.add(row)
            if row.get("status") != "ok":
                failed += 1
                if bar is not None:
                    bar.set_postfix(failed=failed)

        def on_run(row: dict) -> None:
            """Advance the progress bar by one run."""
            if bar is not None:
                bar.update(1)

        try:
            run_cases([p.case for p in todo], on_result, workers, scheduler, on_run=on_run)
            runner = f"dask ({scheduler})" if scheduler else "local process"
        finally:
            if bar is not None:
                bar.close()
        table = writer.table()
    return SweepReport(len(spec.points), skipped, len(todo), failed, time.perf_counter() - t0, out, table, runner)
