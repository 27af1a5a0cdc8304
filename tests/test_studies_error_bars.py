"""The study figures draw ± one standard error where a table has the stderr columns."""

from pathlib import Path

import numpy as np
import pytest

from ldvm_cosim.studies import anderson as anderson_study
from ldvm_cosim.studies import flap as flap_study
from ldvm_cosim.studies.plotting import error_bars, pyplot
from ldvm_cosim.studies.reference import CASES
from ldvm_cosim.sweep import ResultsTable, read_results

ROOT = Path(__file__).resolve().parent.parent


def test_error_bars_only_where_there_are_standard_errors():
    plt = pyplot()
    fig, ax = plt.subplots()
    t = ResultsTable.from_rows([{"key": str(i), "eta": 0.5 + 0.1 * i, "eta_stderr": 0.01 * (i + 1)} for i in range(3)])
    bars = error_bars(ax, [0.1, 0.2, 0.3], t, "eta", color="r")
    assert bars is not None
    segments = bars.lines[2][0].get_segments()
    assert [s[1, 1] - s[0, 1] for s in segments] == pytest.approx([0.02, 0.04, 0.06])
    assert error_bars(ax, [0.1, 0.2, 0.3], t, "ct") is None  # no ct_stderr column
    nan = ResultsTable.from_rows([{"key": "a", "eta": 0.5, "eta_stderr": None}])
    assert error_bars(ax, [0.1], nan, "eta") is None
    plt.close(fig)


def _recording(monkeypatch, module):
    drawn = []

    def spy(*args, **kw):
        bars = error_bars(*args, **kw)
        drawn.append(bars)
        return bars

    monkeypatch.setattr(module, "error_bars", spy)
    return drawn


def test_the_case_figure_on_a_committed_table_with_and_without_stderr(monkeypatch, tmp_path):
    table = read_results(ROOT / "docs/studies/results/anderson.csv")
    assert "eta_stderr" in table.names()  # the committed sweep runs ensembles (run.replicas)
    plain = ResultsTable({k: v for k, v in table.columns.items() if not k.endswith("_stderr")})
    drawn = _recording(monkeypatch, anderson_study)
    anderson_study.case_figure(plain, CASES[2], tmp_path / "plain.png")
    assert drawn and all(b is None for b in drawn)
    drawn.clear()
    path = anderson_study.case_figure(table, CASES[2], tmp_path / "bars.png")
    assert path.stat().st_size > 20_000 and drawn and all(b is not None for b in drawn)


def test_the_flap_figure_draws_bars_from_the_table(monkeypatch, tmp_path):
    from test_studies_flap import synthetic_table

    t = synthetic_table()
    cols = dict(t.columns)
    cols["eta_stderr"] = np.full(len(t), 0.01)
    drawn = _recording(monkeypatch, flap_study)
    flap_study.eta_vs_beta_figure(ResultsTable(cols), flap_study.FLAP_CASES[0], tmp_path / "f.png")
    assert drawn and all(b is not None for b in drawn)
