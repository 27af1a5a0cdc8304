"""Replicas: each point run N times with the pitch amplitude raised by k·ε, combined into one row;
and the cycle standard errors in every row."""

import argparse
import math
from pathlib import Path

import numpy as np
import pytest

from ldvm_cosim.sweep import evaluate_point, load_sweep, parse_sweep, read_results, run_sweep
from ldvm_cosim.sweep.build import build_case
from ldvm_cosim.sweep.replicas import combine_replicas, replica_cases
from ldvm_cosim.sweep.spec import case_key

ROOT = Path(__file__).resolve().parent.parent

BASE = """
[solver]
pivot = 0.3333333333333333
n_nodes = 24
n_fourier = 12
lesp_crit = 0.11

[motion]
kind = "anderson"
h0 = 0.75
alpha0_deg = 15.0
psi_deg = 90.0
strouhal = 0.27

[run]
cycles = 5
steps_per_cycle = 40
{replicas}

[analysis]
cycles = [2, 5]

[sweep]
motion.strouhal = [0.27, 0.3]
"""


def sweep_text(replicas=""):
    return BASE.format(replicas=replicas)


def test_replica_cases_carry_the_perturbation():
    spec = parse_sweep(sweep_text("replicas = 3\nperturbation = 1e-9"))
    point = spec.points[0]
    assert point.n_runs == 3 and point.case["run"]["replicas"] == 3
    cases = replica_cases(point.case)
    plain = parse_sweep(sweep_text()).points[0]
    # replica 0 is the point without the replicas keys, bit for bit (the same key as a plain sweep's)
    assert cases[0] == plain.case and case_key(cases[0]) == plain.key
    assert [c["motion"]["alpha0_deg"] - 15.0 for c in cases] == pytest.approx(
        [0.0, math.degrees(1e-9), math.degrees(2e-9)], rel=1e-6, abs=1e-20)
    assert len({case_key(c) for c in cases}) == 3 and point.key not in {case_key(c) for c in cases}
    # in the case: the resolved pitch amplitude moves by −k·ε (max-AoA reading, ψ = 90°)
    theta = [build_case(c)[0].motion.alpha_amp for c in cases]
    assert np.diff(theta) == pytest.approx([-1e-9, -1e-9], rel=1e-5)
    harmonic = {"motion": {"kind": "harmonic", "k": 0.5, "h_amp": 0.1}, "run": {"cycles": 4, "replicas": 2}}
    assert [c["motion"].get("alpha_amp", 0.0) for c in replica_cases(harmonic)] == [0.0, 1e-9]


@pytest.mark.parametrize("line, match", [
    ("replicas = 0", "replicas = 0: must be an integer >= 1"),
    ("replicas = true", "replicas = True"),
    ("replicas = 2.5", "replicas = 2.5"),
    ("perturbation = 1e-9", "perturbation needs \\[run\\] replicas"),
    ("replicas = 2\nperturbation = -1.0", "perturbation = -1.0"),
])
def test_bad_replica_settings_are_refused_when_the_file_is_read(line, match):
    with pytest.raises(ValueError, match=match):
        parse_sweep(sweep_text(line))


@pytest.mark.parametrize("name", sorted(p.stem for p in (ROOT / "examples/sweeps").glob("*.toml")
                                       if (ROOT / "docs/studies/results" / f"{p.stem}.csv").is_file()))
def test_every_committed_table_holds_every_point_of_its_sweep_file(name):
    """The committed results are those of the sweep files as they are (keys from the case text)."""
    spec = load_sweep(ROOT / "examples/sweeps" / f"{name}.toml", check=False)
    table = read_results(ROOT / "docs/studies/results" / f"{name}.csv")
    assert {p.key for p in spec.points} <= set(table["key"])


def test_a_plain_row_has_the_cycle_stderr_and_no_replica_columns():
    row = evaluate_point(parse_sweep(sweep_text()).points[0].case)
    assert row["status"] == "ok", row["error"]
    assert all(math.isfinite(row[c]) and row[c] > 0 for c in ("ct_stderr", "cp_stderr", "eta_stderr"))
    assert not any(c in row for c in ("n_replicas", "ct_spread", "eta_spread", "ct_cycle_stderr"))


def test_replicas_run_through_the_runner_into_one_row(tmp_path):
    spec = parse_sweep(sweep_text("replicas = 3"))
    out = tmp_path / "rep.csv"
    report = run_sweep(spec, out, workers=2, progress=False)
    assert (report.total, report.ran, report.failed) == (2, 2, 0)
    table = read_results(out)
    assert len(table) == 2 and sorted(table["key"]) == sorted(p.key for p in spec.points)
    row = table.where(key=spec.points[0].key).rows()[0]
    # the same numbers as the replicas run one by one in this process
    runs = [evaluate_point(c) for c in replica_cases(spec.points[0].case)]
    for q in ("ct", "cp", "eta", "cp_heave", "lev_steps"):
        assert row[q] == float(np.mean([r[q] for r in runs]))
    for q in ("ct", "cp", "eta"):
        values = [r[q] for r in runs]
        assert row[f"{q}_spread"] == float(np.std(values, ddof=1))
        assert row[f"{q}_stderr"] == pytest.approx(row[f"{q}_spread"] / math.sqrt(3), rel=1e-12)
        assert row[f"{q}_cycle_stderr"] == pytest.approx(np.mean([r[f"{q}_stderr"] for r in runs]), rel=1e-12)
    assert row["n_replicas"] == 3 and row["run.replicas"] == 3 and row["n_steps"] == runs[0]["n_steps"]
    assert row["alpha_amp_deg"] == runs[0]["alpha_amp_deg"]  # the unperturbed replica's amplitude
    assert row["eta_spread"] > 0  # LEV shedding turns a 1e-9 rad perturbation into a visible spread
    assert row["wall_s"] > max(r["wall_s"] for r in runs) / 10  # the three runs' sum
    again = run_sweep(spec, out, workers=1, progress=False)
    assert (again.skipped, again.ran) == (2, 0)


def test_a_failing_replica_makes_an_error_row():
    point = parse_sweep(sweep_text("replicas = 2")).points[0]
    runs = [evaluate_point(c) for c in replica_cases(point.case)]
    runs[1] = dict(runs[1], status="error", error="RuntimeError: boom")
    row = combine_replicas(point.case, runs)
    assert row["status"] == "error" and row["error"] == "replica 1 of 2: RuntimeError: boom"
    assert row["key"] == point.key and "eta" not in row


def _command(argv):
    from ldvm_cosim.commands import sweep

    parser = argparse.ArgumentParser()
    sweep.register(parser.add_subparsers(dest="command"))
    args = parser.parse_args(argv)
    return args.func(args)


def test_recheck_dry_run_and_export_of_a_replica_table(tmp_path, capsys):
    path = tmp_path / "rep.toml"
    path.write_text(sweep_text("replicas = 2").replace("[0.27, 0.3]", "[0.27]"))
    out = tmp_path / "rep.csv"
    assert _command(["sweep", str(path), "--out", str(out), "--dry-run"]) == 0
    assert "1 to run (2 runs with the replicas)" in capsys.readouterr().out
    assert _command(["sweep", str(path), "--out", str(out), "--workers", "2", "--no-progress"]) == 0
    capsys.readouterr()
    assert _command(["sweep", str(path), "--out", str(out), "--recheck", "1", "--no-progress"]) == 0
    assert "all 1 reproduce bit for bit" in capsys.readouterr().out
    key = read_results(out)["key"][0]
    assert _command(["sweep", str(path), "--out", str(out), "--export-case", key]) == 0
    from ldvm_cosim.case import parse_case

    text = capsys.readouterr().out
    assert "replica 0" in text and parse_case(text).n_steps == 200


# ------------------------------------------------------------------------------ a flexible plate's columns
FLEXIBLE = """
[solver]
pivot = 0.3333333333333333

[motion]
kind = "harmonic"
k = 1.5
h_amp = 0.1
h_phase_deg = -90

[structure]
kind = "plate"
stiffness = 1.0
mass_ratio = 0.1

[run]
cycles = 2
steps_per_cycle = 40
{replicas}

[sweep]
structure.stiffness = [1.0]
"""

PLATE_STATISTICS = ("cp_modes", "tip_amp", "tip_phase_deg", "cp_dissipated")
PLATE_PARAMETERS = ("stiffness_S", "mass_ratio_R", "frequency_ratio", "structure_code")


@pytest.fixture(scope="module")
def flexible_replicas():
    """A coupled flexible-plate point with 3 replicas: its combined row and the replicas' own rows."""
    point = parse_sweep(FLEXIBLE.format(replicas="replicas = 3")).points[0]
    runs = [evaluate_point(c) for c in replica_cases(point.case)]
    assert all(r["status"] == "ok" for r in runs), [r["error"] for r in runs]
    return point, runs, combine_replicas(point.case, runs)


def test_a_flexible_plates_statistics_are_combined_over_the_replicas(flexible_replicas):
    point, runs, row = flexible_replicas
    assert row["status"] == "ok" and row["n_replicas"] == 3
    for q in ("cp_modes", "tip_amp", "cp_dissipated", "iterations"):
        assert row[q] == float(np.mean([r[q] for r in runs])), q
    for q in PLATE_STATISTICS:
        values = np.array([r[q] for r in runs])
        if q == "tip_phase_deg":
            assert row[q] == pytest.approx(np.mean(values), abs=1e-9)   # no wrap here: the plain mean
            values = values - row[q]
        assert row[f"{q}_spread"] == pytest.approx(float(np.std(values, ddof=1)), rel=1e-9, abs=1e-15), q
        assert row[f"{q}_stderr"] == pytest.approx(row[f"{q}_spread"] / math.sqrt(3), rel=1e-12, abs=1e-18), q
    assert row["tip_amp_spread"] > 0          # the replicas differ (pitch amplitude raised by k·1e-9 rad)
    assert row["unconverged_steps"] == max(r["unconverged_steps"] for r in runs)
    assert isinstance(row["unconverged_steps"], int)
    assert abs(row["energy_residual"]) == max(abs(r["energy_residual"]) for r in runs)
    for q in PLATE_PARAMETERS:                 # parameters and the code hash: replica 0's, the same in all
        assert row[q] == runs[0][q] and all(r[q] == runs[0][q] for r in runs), q
    # the flexure's share of CP still closes the power balance of the means
    assert row["cp"] == pytest.approx(row["cp_heave"] + row["cp_pitch"] + row["cp_flap"] + row["cp_modes"],
                                      rel=1e-12)


def test_the_tip_phase_is_averaged_on_the_circle(flexible_replicas):
    point, runs, _ = flexible_replicas
    """Phases 179°, −177° and 180° are 180° + (−1°, +3°, 0°): their mean is 180.67°, i.e. −179.33°,
    not the arithmetic −6°, and their spread that of (−1, 3, 0)."""
    rows = [dict(runs[0], tip_phase_deg=179.0), dict(runs[1], tip_phase_deg=-177.0),
            dict(runs[2], tip_phase_deg=180.0)]
    row = combine_replicas(point.case, rows)
    assert row["tip_phase_deg"] == pytest.approx(-180.0 + 2.0 / 3.0, abs=1e-3)
    assert row["tip_phase_deg_spread"] == pytest.approx(np.std([-1.0, 3.0, 0.0], ddof=1), rel=1e-3)
    assert row["tip_phase_deg_stderr"] == pytest.approx(row["tip_phase_deg_spread"] / math.sqrt(3), rel=1e-12)


def test_one_replica_keeps_the_plain_runs_plate_columns(flexible_replicas):
    """replicas = 1: the plate's columns are the unperturbed run's, bit for bit (spreads NaN)."""
    point, runs, _ = flexible_replicas
    one = parse_sweep(FLEXIBLE.format(replicas="replicas = 1")).points[0]
    row = combine_replicas(one.case, runs[:1])
    for q in (*PLATE_STATISTICS, *PLATE_PARAMETERS, "iterations", "unconverged_steps", "energy_residual"):
        assert row[q] == runs[0][q] and type(row[q]) is type(runs[0][q]), q
    assert all(math.isnan(row[f"{q}_spread"]) for q in PLATE_STATISTICS)
    # and a plain point (no replicas key) has none of the replica columns
    assert not any(f"{q}_spread" in runs[0] for q in PLATE_STATISTICS)
