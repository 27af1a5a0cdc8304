"""`ldvm-cosim run`: the summary gives the cycle means with their standard errors."""

import json
import math
import re

import pytest

from ldvm_cosim.cli import main

CASE = """
[solver]
pivot = 0.3333333333333333
lesp_crit = 0.11
n_nodes = 24
n_fourier = 12
dt = 0.05

[motion]
kind = "anderson"
h0 = 0.75
alpha0_deg = 15.0
psi_deg = 90.0
strouhal = 0.27

[run]
cycles = {cycles}
"""


@pytest.fixture()
def case_file(tmp_path):
    def make(cycles):
        path = tmp_path / f"c{cycles}.toml"
        path.write_text(CASE.format(cycles=cycles))
        return str(path)
    return make


def test_summary_prints_the_standard_errors_and_json_has_them(case_file, capsys):
    path = case_file(6)
    assert main(["run", path, "--no-progress"]) == 0
    text = capsys.readouterr().out
    m = re.search(r"cycles 2-6: CT = (-?\d+\.\d{4}) ± (\d+\.\d{4}), CP = (\d+\.\d{4}) ± (\d+\.\d{4}) .*"
                  r"efficiency = (-?\d+\.\d{3}) ± (\d+\.\d{3})", text)
    assert m, text
    assert "standard error of the mean over cycles 2-6" in text
    assert main(["run", path, "--json"]) == 0
    p = json.loads(capsys.readouterr().out)["propulsion"]
    assert p["n_cycles"] == 5 and p["cycles"] == [2, 6]
    for name in ("ct_stderr", "cp_stderr", "eta_stderr"):
        assert isinstance(p[name], float) and math.isfinite(p[name]) and p[name] >= 0
    assert float(m.group(2)) == pytest.approx(p["ct_stderr"], abs=6e-5)


def test_too_few_cycles_say_so_and_give_null(case_file, capsys):
    path = case_file(4)
    assert main(["run", path, "--no-progress"]) == 0
    text = capsys.readouterr().out
    assert "±" not in text
    assert re.search(r"no standard error: it needs at least 4 averaged cycles, cycles 2-\d are [23];", text), text
    assert main(["run", path, "--json"]) == 0
    out = capsys.readouterr().out
    assert "NaN" not in out
    p = json.loads(out)["propulsion"]
    assert p["ct_stderr"] is None and p["eta_stderr"] is None
