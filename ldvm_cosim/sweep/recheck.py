"""Run again some points of a finished table and say whether the current solver reproduces them.

A results table keeps its rows whatever solver made them (a resumed sweep skips finished points),
and each row names its solver code (``code``). After an upgrade, ``recheck`` answers the question
"do my tables still hold?" without running the whole sweep: it re-evaluates ``n`` of the table's
successful rows (spread evenly over the table in key order, so the choice is reproducible), exactly
as the sweep ran them (a row of replicas: all its replicas, combined again), and compares the
results columns. The table is not modified.

Equal bits mean the current code computes these points exactly as the table's code did. A
difference is not by itself an error: with LEV shedding the cycle means scatter under round-off by a
few per cent (``benchmarks/RESULTS.md``), so a change of summation order alone shows up there.
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass, field
from pathlib import Path

from .evaluate import RESULT_COLUMNS, solver_code_hash
from .results import read_results

__all__ = ["recheck", "RecheckReport", "COMPARED_COLUMNS"]

COMPARED_COLUMNS = (*RESULT_COLUMNS, "n_tev", "n_lev", "lev_steps", "max_abs_cl", "max_abs_cd")


@dataclass
class RecheckReport:
    """The outcome of a recheck: each re-run point compared with its stored row.

    Attributes
    ----------
    table : str
        The path of the results table.
    points : list of dict
        One dict per re-run point: ``key``, ``equal``, ``max_rel_diff`` over :data:`COMPARED_COLUMNS`,
        ``diffs`` {column: (table, now)} for the columns that differ, ``status``, ``error``.
    table_codes : list of str
        The code hashes of the re-run rows.
    code : str
        The current solver's hash.
    """

    table: str
    points: list[dict] = field(default_factory=list)
    table_codes: list[str] = field(default_factory=list)
    code: str = ""

    @property
    def n_equal(self) -> int:
        """The number of points reproduced bit for bit."""
        return sum(p["equal"] for p in self.points)

    @property
    def all_equal(self) -> bool:
        """Whether every point was reproduced bit for bit."""
        return self.n_equal == len(self.points)

    @property
    def max_rel_diff(self) -> float:
        """The largest relative difference over all points (0 with none)."""
        return max((p["max_rel_diff"] for p in self.points), default=0.0)

    def summary(self) -> str:
        """A text summary: the solver codes, how many points reproduce, and the worst column of each that differs.

        Returns
        -------
        str
            One line, plus one line per point that differs.
        """
        codes = ", ".join(sorted(set(self.table_codes))) or "-"
        head = (f"{self.table}: {len(self.points)} points run again with solver code {self.code} "
                f"(the rows were made by {codes}): ")
        if self.all_equal:
            return head + f"all {len(self.points)} reproduce bit for bit"
        lines = [head + f"{self.n_equal} reproduce bit for bit, {len(self.points) - self.n_equal} differ "
                        f"(largest relative difference {self.max_rel_diff:.2e} over {', '.join(COMPARED_COLUMNS)})"]
        for p in self.points:
            if not p["equal"]:
                worst = max(p["diffs"], key=lambda c: _rel(*p["diffs"][c]))
                a, b = p["diffs"][worst]
                lines.append(f"  {p['key']}: {worst} {a!r} -> {b!r}")
        return "\n".join(lines)

    def as_dict(self) -> dict:
        """The report as plain data (for JSON).

        Returns
        -------
        dict
            ``table``, ``code``, ``table_codes``, ``n_points``, ``n_equal``, ``all_equal``,
            ``max_rel_diff``, ``points``.
        """
        return {"table": self.table, "code": self.code, "table_codes": sorted(set(self.table_codes)),
                "n_points": len(self.points), "n_equal": self.n_equal, "all_equal": self.all_equal,
                "max_rel_diff": self.max_rel_diff, "points": self.points}


def _rel(a, b) -> float:
    """Relative difference |a − b| / max(|a|, |b|): 0 if equal, inf if only one is None or NaN."""
    if a == b:
        return 0.0
    if a is None or b is None or (isinstance(a, float) and math.isnan(a)) or (isinstance(b, float) and math.isnan(b)):
        return math.inf
    return abs(float(a) - float(b)) / max(abs(float(a)), abs(float(b)), 1e-300)


def recheck(table_path: str | Path, n: int, workers: int | None = None, progress: bool = False) -> RecheckReport:
    """Re-evaluate ``n`` ok rows of a results table and compare them with the stored values.

    The rows are spread evenly over the table in key order (a reproducible choice) and run in local
    processes, one thread each, exactly as the sweep ran them (a row of replicas: all its replicas,
    combined again). :data:`COMPARED_COLUMNS` are compared bitwise, as the table stores ``repr`` of each
    float. The table is not modified.

    Parameters
    ----------
    table_path : str or Path
        The results table.
    n : int
        Points to run again (at most the number of ok rows).
    workers : int, optional
        Worker processes.
    progress : bool, optional
        Show a progress bar.

    Returns
    -------
    RecheckReport
        The comparison, points sorted by key.

    Raises
    ------
    ValueError
        If ``n`` is not an integer >= 1, the table does not exist, is not a sweep results table (no
        ``status`` or ``case`` column), or has no successful rows.
    """
    from .replicas import run_cases

    if not (isinstance(n, int) and n >= 1):
        raise ValueError(f"recheck: n = {n!r}: must be an integer >= 1")
    path = Path(table_path)
    if not path.exists():
        raise ValueError(f"recheck: {path}: no such results table")
    table = read_results(path)
    if "status" not in table or "case" not in table:
        raise ValueError(f"recheck: {path}: not a sweep results table (no 'status' or 'case' column)")
    rows = sorted((r for r in table.rows() if r.get("status") == "ok"), key=lambda r: r["key"])
    if not rows:
        raise ValueError(f"recheck: {path}: no successful rows to run again")
    n = min(n, len(rows))
    chosen = [rows[(i * len(rows)) // n] for i in range(n)]
    stored = {r["key"]: r for r in chosen}
    report = RecheckReport(str(path), table_codes=[str(r.get("code", "")) for r in chosen], code=solver_code_hash())
    bar = None
    if progress:
        from tqdm import tqdm

        bar = tqdm(total=n, unit="run", desc=f"recheck {path.name}", dynamic_ncols=True)

    def compare(row: dict) -> None:
        """Compare a fresh row with its stored row and add the point to the report."""
        old = stored[row["key"]]
        diffs = {c: (old.get(c), _as_stored(row.get(c))) for c in COMPARED_COLUMNS
                 if _rel(old.get(c), _as_stored(row.get(c))) != 0.0}
        point = {"key": row["key"], "equal": not diffs and row.get("status") == "ok",
                 "max_rel_diff": max((_rel(*d) for d in diffs.values()), default=0.0),
                 "diffs": diffs, "status": row.get("status"), "error": row.get("error", "")}
        report.points.append(point)
        if bar is not None:
            bar.update(1)

    try:
        run_cases([json.loads(r["case"]) for r in chosen], compare, workers=workers)
    finally:
        if bar is not None:
            bar.close()
    report.points.sort(key=lambda p: p["key"])
    return report


def _as_stored(v):
    """A fresh value as the table would read it back (ints and bools as the CSV reader types them)."""
    if isinstance(v, bool) or v is None:
        return v
    if isinstance(v, (int, float)):
        return float(v)
    return v
