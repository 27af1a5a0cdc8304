"""The tidy results table: types survive CSV and Parquet, rows are journalled, resume knows what is done."""

import math

import numpy as np
import pytest
from pathlib import Path

from ldvm_cosim.sweep import ResultsTable, ResultsWriter, read_results
from ldvm_cosim.sweep.results import journal_path

ROWS = [
    {"key": "a1", "status": "ok", "error": "", "solver.foil": "0012", "solver.lesp_crit": 0.11, "eta": 0.5,
     "periodic": True},
    {"key": "b2", "status": "ok", "error": "", "solver.foil": "flat", "eta": 0.25, "periodic": False},
    {"key": "c3", "status": "error", "error": "ValueError: boom", "solver.foil": "flat"},
]


def test_csv_round_trip_keeps_types(tmp_path):
    path = tmp_path / "r.csv"
    with ResultsWriter(path) as w:
        for r in ROWS:
            w.add(r)
    t = read_results(path)
    assert len(t) == 3 and t.names()[:3] == ["key", "status", "error"]
    assert t["eta"].dtype == float and math.isnan(t["eta"][2])
    assert list(t["solver.foil"]) == ["0012", "flat", "flat"]          # digits stay text
    assert t["solver.lesp_crit"][0] == 0.11 and np.isnan(t["solver.lesp_crit"][1])
    assert list(t["periodic"][:2]) == [True, False] and t["periodic"][2] is None
    assert t.where(**{"solver.lesp_crit": None})["key"].tolist() == ["b2", "c3"]
    assert t.where(solver__foil="flat", status="ok")["key"].tolist() == ["b2"]
    assert t.unique("solver.lesp_crit") == [0.11, None]


def test_resume_knows_finished_keys_and_retries_failures(tmp_path):
    path = tmp_path / "r.csv"
    with ResultsWriter(path) as w:
        for r in ROWS:
            w.add(r)
    w2 = ResultsWriter(path)
    assert w2.done_keys == {"a1", "b2"}                      # the failed run is not "done"
    w2.add({"key": "c3", "status": "ok", "error": "", "eta": 0.75, "n_lev": 3.0})  # rerun, new column
    w2.close()
    t = read_results(path)
    assert len(t) == 3
    assert t.where(key="c3")["eta"][0] == 0.75 and t.where(key="c3")["status"][0] == "ok"
    assert np.isnan(t.where(key="a1")["n_lev"][0])


def test_a_row_cut_short_by_a_kill_is_ignored(tmp_path):
    path = tmp_path / "r.csv"
    with ResultsWriter(path) as w:
        w.add(ROWS[0])
        w.add(ROWS[1])
    with path.open("a") as fh:
        fh.write("d4,ok,,fl")  # an interrupted write
    t = read_results(path)
    assert t["key"].tolist() == ["a1", "b2"]


def test_csv_is_on_disk_after_every_row(tmp_path):
    path = tmp_path / "r.csv"
    w = ResultsWriter(path)
    w.add(ROWS[0])
    assert read_results(path)["key"].tolist() == ["a1"]  # before close
    w.close()


def test_parquet_round_trip_and_journal(tmp_path):
    pytest.importorskip("pyarrow")
    path = tmp_path / "r.parquet"
    w = ResultsWriter(path)
    w.add(ROWS[0])
    assert journal_path(path).exists() and not path.exists()
    assert read_results(path)["key"].tolist() == ["a1"]  # an unfinished sweep is readable
    w.add(ROWS[1])
    w.add(ROWS[2])
    w.close()
    assert path.exists() and not journal_path(path).exists()
    t = read_results(path)
    assert list(t["solver.foil"]) == ["0012", "flat", "flat"]
    assert t["eta"][1] == 0.25 and math.isnan(t["eta"][2])
    assert ResultsWriter(path).done_keys == {"a1", "b2"}


def test_bad_suffix_and_missing_file(tmp_path):
    with pytest.raises(ValueError, match="suffix must be .csv or .parquet"):
        ResultsWriter(tmp_path / "r.xlsx")
    with pytest.raises(FileNotFoundError, match="no such file"):
        read_results(tmp_path / "none.csv")


def test_table_filters_sort_and_write(tmp_path):
    t = ResultsTable.from_rows(ROWS[:2]).sort("eta")
    assert t["key"].tolist() == ["b2", "a1"]
    t.write(tmp_path / "x.csv")
    assert read_results(tmp_path / "x.csv")["key"].tolist() == ["b2", "a1"]
    with pytest.raises(KeyError, match="no column 'nope'"):
        t["nope"]


def test_code_hash_covers_every_module_the_solver_imports():
    """A row's ``code`` must change when any code that decides its numbers changes: every module of
    the package that the solver or the driver imports, directly or through another one, is hashed."""
    import ast
    from pathlib import PurePosixPath

    import ldvm_cosim
    from ldvm_cosim.sweep.evaluate import solver_sources

    root = Path(ldvm_cosim.__file__).parent
    sources = solver_sources()

    def module_file(package: PurePosixPath, dotted: str) -> str:
        path = package.joinpath(*dotted.split(".")) if dotted else package
        return (path.as_posix() + "/__init__.py") if (root / path).is_dir() else path.as_posix() + ".py"

    seen, todo = set(), ["aero/solver.py", "simulate.py"]
    while todo:
        name = todo.pop()
        if name in seen or not (root / name).is_file():  # `from . import name` of a non-module
            continue
        seen.add(name)
        here = PurePosixPath(name).parent
        for node in ast.walk(ast.parse((root / name).read_text())):
            if isinstance(node, ast.ImportFrom) and node.level >= 1:
                package = here
                for _ in range(node.level - 1):
                    package = package.parent
                if node.module:  # from .module import name
                    todo.append(module_file(package, node.module))
                else:  # from . import module
                    todo.extend(module_file(package, alias.name) for alias in node.names)
    seen = {s for s in seen if s != "__init__.py" and not s.endswith("/__init__.py") or s.startswith("aero/")}
    assert {"aero/kernels.py", "aero/substep.py", "timeseries.py"} <= seen
    assert seen <= set(sources), sorted(seen - set(sources))
    assert all((root / f).is_file() for f in sources)
