"""``ldvm-cosim flutter``: section from options or a case file, the three methods, JSON, errors."""

import argparse
import json
import math

import pytest

from ldvm_cosim.commands import flutter as flutter_command

LPW_ARGS = ["--mu", "100", "--a", "-0.5", "--x-alpha", "0.25", "--r-alpha2", "0.25", "--omega-h", "0.2"]
NACA685_2DOF_ARGS = ["--kappa", "0.25", "--a", "-0.4", "--x-alpha", "0.2", "--r-alpha2", "0.25", "--omega-h", "0.25"]
NACA685_CASE = """
[section]
kappa = 0.25
a = -0.4
x_alpha = 0.2
r_alpha2 = 0.25
omega_h = 0.25
c = 0.6
x_beta = 0.0
r_beta2 = 0.0012
omega_beta = 0.30618621784789724   # omega_h sqrt(1.5)

[flutter]
method = "exact"
"""


pytestmark = pytest.mark.usefixtures("one_numba_thread")  # tests/conftest.py


def run(capsys, *argv):
    rc = flutter_command.main(list(argv))
    out = capsys.readouterr()
    return rc, out.out, out.err


def test_registers_a_flutter_subcommand_returning_an_int():
    parser = argparse.ArgumentParser()
    sub = parser.add_subparsers(dest="command")
    flutter_command.register(sub)
    args = parser.parse_args(["flutter", *LPW_ARGS, "--json"])
    assert callable(args.func) and args.mu == 100.0 and args.omega_h == 0.2


@pytest.mark.parametrize("method, speed", [("exact", 6.2566), ("jones", 6.2851)])
def test_lee_price_wong_from_options(capsys, method, speed):
    rc, out, _ = run(capsys, *LPW_ARGS, "--method", method, "--json")
    assert rc == 0
    d = json.loads(out)
    assert d["flutter_speed"] == pytest.approx(speed, abs=1e-3)
    assert d["frequency_ratio"] == pytest.approx(d["reduced_frequency"] * d["flutter_speed"], rel=1e-9)
    assert d["method"] == method


def test_naca685_from_a_case_file_and_options_override_it(capsys, tmp_path):
    case = tmp_path / "naca685.toml"
    case.write_text(NACA685_CASE)
    rc, out, _ = run(capsys, str(case), "--json")
    assert rc == 0 and json.loads(out)["flutter_speed"] == pytest.approx(0.6918, abs=1e-3)
    # the flap locked is the 2-DOF section: drop the flap by giving a case without it
    rc, out, _ = run(capsys, *NACA685_2DOF_ARGS, "--json")
    assert json.loads(out)["flutter_speed"] == pytest.approx(1.5448, abs=1e-3)
    # an option overrides the file
    rc, out, _ = run(capsys, str(case), "--mu", "8", "--json")
    assert rc == 0 and json.loads(out)["section"]["mu"] == 8.0


def test_human_readable_report(capsys):
    rc, out, _ = run(capsys, *LPW_ARGS)
    assert rc == 0 and "exact (Theodorsen)" in out and "6.25662" in out


@pytest.mark.parametrize("argv, message", [
    (["--mu", "-1", "--a", "-0.5", "--x-alpha", "0.25", "--r-alpha2", "0.25", "--omega-h", "0.2"], "mu"),
    (["--a", "-0.5", "--x-alpha", "0.25", "--r-alpha2", "0.25"], "missing mu, omega_h"),
    ([*LPW_ARGS, "--r-beta2", "0.01"], "without the hinge position c"),
    ([*LPW_ARGS, "--mu", "1", "--kappa", "0.5"], "mu or kappa"),
    ([*LPW_ARGS, "--method", "time-domain", "--k-dt", "-1"], "k_dt"),
    ([*LPW_ARGS, "--alpha0-deg", "20"], "small"),
    ([*LPW_ARGS, "--cubic", "beta", "3"], "no beta"),
    ([*LPW_ARGS, "--record", "x.mcap"], "lesp_crit"),
])
def test_bad_parameters_are_named(capsys, argv, message):
    rc, out, err = run(capsys, *argv)
    assert rc == 2 and message in err and "Traceback" not in err


def test_bad_case_files_are_named(capsys, tmp_path):
    rc, _, err = run(capsys, str(tmp_path / "missing.toml"))
    assert rc == 2 and "no such file" in err
    bad = tmp_path / "bad.toml"
    bad.write_text(NACA685_CASE + "\n[flutter.extra]\nfoo = 1\n")
    rc, _, err = run(capsys, str(bad))
    assert rc == 2 and "extra" in err
    bad.write_text(NACA685_CASE.replace("x_beta", "x_gamma"))
    rc, _, err = run(capsys, str(bad))
    assert rc == 2 and "x_gamma" in err


def test_time_domain_quick_search_with_figures(capsys, tmp_path):
    """A coarse, short search (explicit master, k dt = 0.04, 6 periods, 2 % bracket): within 3 %."""
    rc, out, _ = run(capsys, *NACA685_2DOF_ARGS, "--method", "time-domain", "--master", "explicit", "--k-dt", "0.04",
                     "--periods", "6", "--rtol", "0.02", "--max-runs", "5", "--response-periods", "6",
                     "--plot", str(tmp_path), "--json")
    assert rc == 0
    d = json.loads(out)
    assert d["flutter_speed"] == pytest.approx(d["linear"]["flutter_speed"], rel=0.03)
    assert d["linear"]["flutter_speed"] == pytest.approx(1.5448, abs=1e-3)
    assert {"reduced_frequency", "frequency_ratio", "evaluations", "jones"} <= set(d)
    assert len(d["figures"]) == 2 and all((tmp_path / f).exists() for f in ("growth_rate.png", "responses.png"))


def test_limit_cycle_run_is_reported_and_recorded(capsys, tmp_path):
    rec = tmp_path / "lco.mcap"
    rc, out, _ = run(capsys, "--mu", "20", "--a", "-0.3", "--x-alpha", "0.05", "--r-alpha2", "0.25", "--omega-h", "1",
                     "--lesp-crit", "0.11", "--lco-speeds", "0.934", "--lco-duration", "30", "--lco-alpha0-deg", "20",
                     "--lco-master", "explicit", "--record", str(rec), "--plot", str(tmp_path), "--json")
    assert rc == 0
    d = json.loads(out)
    assert d["flutter_speed"] == pytest.approx(0.70067, abs=1e-4)
    lc = d["limit_cycles"][0]
    assert lc["speed_index"] == 0.934 and lc["levs_shed"] > 0
    assert 0.9 < lc["frequency_ratio"] < 1.2 and lc["alpha_amplitude_deg"] > 1.0
    assert rec.exists() and lc["recording"] == str(rec)
    assert (tmp_path / "limit_cycle_U0.934.png").exists()
    # the recording holds every step; the limit-cycle analysis of it gives the same answer
    from ldvm_cosim.flutter.time_domain import limit_cycle
    from ldvm_cosim.flutter.recorded import history_from_recording

    hist = history_from_recording(rec)
    assert len(hist) == 2000 and hist.meta["speed_index"] == 0.934
    assert hist.initial.alpha == pytest.approx(math.radians(20))
    again = limit_cycle(hist, 0.934)
    assert math.degrees(again.alpha_amplitude) == pytest.approx(lc["alpha_amplitude_deg"], rel=1e-12)
    assert again.frequency_ratio == pytest.approx(lc["frequency_ratio"], rel=1e-12)
