"""The local process runner and the command: a tiny grid runs, resumes and reports failures."""

import argparse
import math

import pytest

from ldvm_cosim.sweep import evaluate_point, load_sweep, read_results, run_sweep

TINY = """
[solver]
pivot = 0.3333333333333333
n_nodes = 24
n_fourier = 12

[motion]
kind = "anderson"
h0 = 0.75
alpha0_deg = 15.0
psi_deg = 90.0
strouhal = 0.27

[run]
cycles = 2
steps_per_cycle = 40

[sweep]
motion.strouhal = [0.2, 0.3]
solver.hinge = ["none", 0.7]
"""


@pytest.fixture()
def tiny(tmp_path):
    path = tmp_path / "tiny.toml"
    path.write_text(TINY)
    return path


def test_evaluate_point_row(tiny):
    p = load_sweep(tiny).points[0]
    row = evaluate_point(p.case)
    assert row["status"] == "ok", row["error"]
    assert row["key"] == p.key and row["motion.strouhal"] == 0.2 and row["threads"] == 1
    assert row["first_cycle"] == 2 and row["last_cycle"] == 2 and row["n_steps"] == 80
    assert math.isclose(row["eta"], row["ct"] / row["cp"])
    assert math.isclose(row["cp"], row["cp_heave"] + row["cp_pitch"] + row["cp_flap"], rel_tol=1e-9)
    assert row["load_spike"] < 3 and row["case"].startswith("{")


def test_a_failing_run_is_a_row_not_a_crash(tiny):
    case = load_sweep(tiny).points[0].case
    case["solver"]["alpha_limit_deg"] = 5.0  # the Anderson pitch exceeds it during the run
    row = evaluate_point(case)
    assert row["status"] == "error" and "alpha" in row["error"] and math.isnan(row.get("eta", math.nan))


def test_local_runner_runs_resumes_and_adds_new_points(tiny, tmp_path):
    out = tmp_path / "res.csv"
    spec = load_sweep(tiny)
    first = run_sweep(spec, out, workers=2, progress=False)
    assert (first.total, first.skipped, first.ran, first.failed) == (4, 0, 4, 0)
    t = read_results(out)
    assert len(t) == 4 and set(t["status"]) == {"ok"} and set(t["threads"]) == {1.0}
    assert len(set(t["worker"])) == 2  # two worker processes

    again = run_sweep(spec, out, workers=2, progress=False)
    assert (again.skipped, again.ran) == (4, 0)

    tiny.write_text(TINY.replace("[0.2, 0.3]", "[0.2, 0.3, 0.4]"))
    more = run_sweep(load_sweep(tiny), out, workers=1, progress=False)
    assert (more.skipped, more.ran) == (4, 2)
    t = read_results(out)
    assert sorted(set(t["motion.strouhal"])) == [0.2, 0.3, 0.4] and len(t) == 6


def _command(argv):
    from ldvm_cosim.commands import sweep

    parser = argparse.ArgumentParser()
    sweep.register(parser.add_subparsers(dest="command"))
    args = parser.parse_args(argv)
    return args.func(args)


def test_command_dry_run_limit_and_export(tiny, tmp_path, capsys):
    out = tmp_path / "res.csv"
    assert _command(["sweep", str(tiny), "--out", str(out), "--dry-run"]) == 0
    assert "4 points" in capsys.readouterr().out
    assert _command(["sweep", str(tiny), "--out", str(out), "--limit", "1", "--workers", "1", "--no-progress"]) == 0
    assert "1 run (0 failed)" in capsys.readouterr().out
    key = read_results(out)["key"][0]
    assert _command(["sweep", str(tiny), "--out", str(out), "--export-case", key]) == 0
    text = capsys.readouterr().out
    from ldvm_cosim.case import parse_case

    case = parse_case(text)  # a case file for `ldvm-cosim run`, with the sweep's time step
    row = read_results(out).rows()[0]
    assert case.config.dt == row["dt"] and case.n_steps == row["n_steps"]
    with pytest.raises(ValueError, match="--workers = 0"):
        _command(["sweep", str(tiny), "--out", str(out), "--workers", "0"])
    with pytest.raises(ValueError, match="no point of tiny has that key"):
        _command(["sweep", str(tiny), "--export-case", "ffff"])


def test_recheck_reproduces_a_table_and_finds_a_changed_row(tiny, tmp_path, capsys):
    """`--recheck N` runs N finished points again: bit for bit equal on an untouched table; a stored
    value changed by one part in 10¹² is reported (exit status 1), and the table is left as it was."""
    import json

    out = tmp_path / "res.csv"
    assert _command(["sweep", str(tiny), "--out", str(out), "--workers", "2", "--no-progress"]) == 0
    capsys.readouterr()
    assert _command(["sweep", str(tiny), "--out", str(out), "--recheck", "3", "--no-progress"]) == 0
    assert "all 3 reproduce bit for bit" in capsys.readouterr().out

    table = read_results(out)
    rows = table.rows()
    victim = sorted(r["key"] for r in rows)[0]  # the first in key order is always among those re-run
    for r in rows:
        if r["key"] == victim:
            r["eta"] = r["eta"] * (1.0 + 1e-12)
    type(table).from_rows(rows).write(out)
    before = out.read_bytes()
    assert _command(["sweep", str(tiny), "--out", str(out), "--recheck", "3", "--json"]) == 1
    report = json.loads(capsys.readouterr().out)
    assert report["n_points"] == 3 and report["n_equal"] == 2 and not report["all_equal"]
    (bad,) = [p for p in report["points"] if not p["equal"]]
    assert bad["key"] == victim and list(bad["diffs"]) == ["eta"] and 5e-13 < bad["max_rel_diff"] < 2e-12
    assert out.read_bytes() == before
    with pytest.raises(ValueError, match="--recheck = 0"):
        _command(["sweep", str(tiny), "--out", str(out), "--recheck", "0"])
    with pytest.raises(ValueError, match="no such results table"):
        _command(["sweep", str(tiny), "--out", str(tmp_path / "none.csv"), "--recheck", "2"])
