"""The validation report's gust sections (ldvm_cosim.validation.report): Küssner, Sears and the coupled
gust envelope write their tables and figures."""

import re

import pytest

from ldvm_cosim.validation.report import (GUST_CASE, gust_envelope_section, gust_section, kussner_section,
                                          sears_section)

SMALL_CASE = """
[section]
mu = 4.0
a = -0.4
x_alpha = 0.2
r_alpha2 = 0.25
omega_h = 0.25

[gust]
kind = "one_minus_cosine"
amplitude = 0.01
length = 5.0

[run]
speed_index = 1.2
dt = 0.03
"""


def _table_rows(md: str, first_cell: str) -> list[str]:
    """The markdown table rows whose first cell is ``first_cell``."""
    return [line for line in md.splitlines() if re.match(rf"\| {re.escape(first_cell)} \|", line)]


def test_the_kussner_section_tabulates_both_steps_and_draws_the_figure(tmp_path):
    md = kussner_section(tmp_path, lambda line: None)
    assert "| dt | s ≥ 2 | s ≥ 2.1 |" in md
    for dt in ("0.015", "0.0075"):
        (row,) = _table_rows(md, dt)
        assert row.count("(s = ") == 2
    # dt = 0.015 misses the target for s >= 2 (the front leaving the trailing edge) and meets it from 2.1
    assert "✗" in _table_rows(md, "0.015")[0] and "**not met**" in md
    assert (tmp_path / "kussner.png").stat().st_size > 10_000
    assert "![Küssner](kussner.png)" in md


def test_the_sears_section_tabulates_k_and_leaves_k01_to_the_full_report(tmp_path):
    md = sears_section(tmp_path, lambda line: None, include_k01=False)
    assert "| k | dt | cycles | error | amplitude | phase |" in md
    assert [len(_table_rows(md, k)) for k in ("0.5", "1", "2", "0.1")] == [1, 1, 1, 0]
    assert "within the target 2 %" in md


def test_the_envelope_section_tabulates_each_h_and_draws_the_figure(tmp_path):
    case = tmp_path / "case.toml"
    case.write_text(SMALL_CASE)
    lines = []
    md = gust_envelope_section(tmp_path, lines.append, quick=True, case=case, lengths=[1.0, 2.0], settle=5.0,
                               curve_points=3)
    assert [len(_table_rows(md, h)) for h in ("1", "2")] == [1, 1]
    assert all(row.count("%") == 3 for row in _table_rows(md, "1") + _table_rows(md, "2"))
    assert len(lines) == 3 and "dt = 0.03" in md and "2H + 5 c/U" in md
    assert (tmp_path / "gust_envelope_report.png").stat().st_size > 10_000
    assert "![Coupled gust envelope](gust_envelope_report.png)" in md


def test_the_envelope_case_of_the_report_exists():
    assert GUST_CASE.is_file()


@pytest.mark.validation
def test_the_quick_gust_section_writes_every_table_and_figure(tmp_path):
    md = gust_section(tmp_path, lambda line: None, quick=True)
    for head in ("## Küssner", "## Sears", "## Coupled gust response"):
        assert head in md
    assert [len(_table_rows(md, h)) for h in ("2.5", "10")] == [1, 1]
    for name in ("kussner.png", "gust_envelope_report.png"):
        assert (tmp_path / name).is_file()
