"""The advice on LEV runs' settings (ldvm_cosim.advice), and that `ldvm-cosim run` reports it."""

import json

import pytest

from ldvm_cosim import Scheme, SolverConfig
from ldvm_cosim.advice import LEV_DT_FOR_MEANS, LEV_DT_SPIKES, lev_advice
from ldvm_cosim.cli import main


def settings(config, shed=True):
    return [a.setting for a in lev_advice(config, shed)]


def test_no_lev_no_advice():
    assert lev_advice(SolverConfig(lesp_crit=0.11, dt=0.015), shed_levs=False) == []


def test_the_default_step_with_levs_is_advised_against_and_the_nodes_only_below_it():
    assert settings(SolverConfig(lesp_crit=0.11, dt=0.015)) == ["dt", "replicas"]
    assert settings(SolverConfig(lesp_crit=0.11, dt=LEV_DT_FOR_MEANS)) == ["n_nodes", "replicas"]
    assert settings(SolverConfig(lesp_crit=0.11, dt=0.005, n_nodes=140, n_fourier=70)) == ["replicas"]


def test_the_step_is_compared_in_chord_transit_times():
    # dt 0.003 s with U = 10 m/s and c = 2 m is 0.015 c/U
    cfg = SolverConfig(lesp_crit=0.11, dt=0.003, chord=2.0, u_ref=10.0)
    (dt_rule,) = [a for a in lev_advice(cfg, True) if a.setting == "dt"]
    assert "dt = 0.015 c/U" in dt_rule.message
    assert "dt" not in settings(SolverConfig(lesp_crit=0.11, dt=0.0015, chord=2.0, u_ref=10.0, n_nodes=140))


def test_small_steps_want_the_swept_tev_core_and_even_then_smaller_ones_can_spike():
    base = dict(lesp_crit=0.19, n_nodes=140, n_fourier=70)
    assert "scheme.plate_core_swept_tev" in settings(SolverConfig(dt=0.002, **base))
    assert "scheme.plate_core_swept_tev" not in settings(SolverConfig(dt=LEV_DT_SPIKES, **base))
    knob = Scheme(plate_core_swept_tev=True)
    assert settings(SolverConfig(dt=0.002, scheme=knob, **base)) == ["replicas"]
    (rule,) = [a for a in lev_advice(SolverConfig(dt=0.00125, scheme=knob, **base), True)
               if a.setting == "scheme.plate_core_swept_tev"]
    assert "even with the swept-TEV core" in rule.message


def test_euler_levs_and_a_flap_are_named():
    assert "scheme.lev_convection" in settings(SolverConfig(lesp_crit=0.11, scheme=Scheme(lev_convection="euler")))
    assert "scheme.lev_convection" in settings(SolverConfig(lesp_crit=0.11, scheme="classic"))
    assert "hinge" in settings(SolverConfig(lesp_crit=0.11, hinge=0.75))
    assert "hinge" not in settings(SolverConfig(lesp_crit=0.11, hinge=None))


# the reference kinematics on a coarse chord (24 nodes): LEVs within a few steps, runs of a second
COARSE = """
[solver]
pivot = 0.3333333333333333
n_nodes = 24
n_fourier = 12
{solver}
[motion]
kind = "anderson"
h0 = 0.75
alpha0_deg = 15.0
psi_deg = 90.0
strouhal = 0.27

[run]
cycles = 2
{run}
"""
CASE = COARSE.format(solver="lesp_crit = {lesp}\ndt = 0.05\n", run="")


@pytest.mark.parametrize("lesp, shed", [(0.11, True), (5.0, False)])
def test_run_prints_the_advice_only_when_levs_were_shed(tmp_path, capsys, lesp, shed):
    path = tmp_path / "c.toml"
    path.write_text(CASE.format(lesp=lesp))
    assert main(["run", str(path), "--json"]) == 0
    s = json.loads(capsys.readouterr().out)
    assert (s["n_lev"] > 0) == shed
    assert [a["setting"] for a in s["advice"]] == (["dt", "replicas"] if shed else [])
    assert main(["run", str(path), "--no-progress"]) == 0
    text = capsys.readouterr().out
    assert ("advice for LEV runs" in text) == shed
    if shed:
        assert "    - dt = 0.05 c/U with LEVs" in text
        assert max(len(line) for line in text.splitlines() if line.startswith("    ")) <= 100


SWEEP = COARSE.format(solver="", run="steps_per_cycle = 40\n{replicas}") + """
[sweep]
solver.lesp_crit = ["none", 0.11]
solver.hinge = ["none", 0.7]
"""


@pytest.mark.parametrize("replicas", ["", "replicas = 2"])
def test_sweep_counts_the_advice_over_the_points_that_shed(tmp_path, capsys, replicas):
    path = tmp_path / "s.toml"
    path.write_text(SWEEP.format(replicas=replicas))
    assert main(["sweep", str(path), "--out", str(tmp_path / "r.csv"), "--workers", "1", "--no-progress"]) == 0
    lines = capsys.readouterr().out.splitlines()
    start = next(k for k, line in enumerate(lines) if line.startswith("advice for the 2 points that shed LEVs"))
    rules = []  # each rule's wrapped lines joined
    for line in lines[start + 1:]:
        if line.startswith("  - "):
            rules.append(line)
        elif line.startswith("    ") and rules:
            rules[-1] += " " + line.strip()
    assert rules[0].startswith("  - [2 of 2] dt = 0.1389 c/U")  # 40 steps per cycle of 5.56 c/U
    assert any(r.startswith("  - [1 of 2] a flap with LEVs") for r in rules)
    assert any("one run is one sample" in r for r in rules) == (not replicas)


@pytest.mark.parametrize("shedding", [True, False])
def test_the_fmu_logs_the_advice_at_terminate_when_its_wake_holds_levs(shedding):
    from ldvm_cosim.fmu.aero.adapter import AeroAdapter
    from ldvm_cosim.fmu.aero.variables import vr_of

    messages = []
    fmu = AeroAdapter(lambda status, text: messages.append(text))
    fmu.set("Boolean", [vr_of("lev_shedding")], [shedding])
    fmu.set("Real", [vr_of("lesp_crit"), vr_of("hinge")], [0.11, 0.75])
    fmu.set("Integer", [vr_of("n_nodes"), vr_of("n_fourier")], [24, 12])
    fmu.set("Real", [vr_of("alpha")], [0.3])                       # an impulsive start at 17°
    assert fmu.exit_initialisation()
    for k in range(10):
        assert fmu.do_step(0.015 * k, 0.015)
    assert (fmu.solver.wake.n_lev > 0) == shedding
    fmu.terminate()
    advice = [m for m in messages if m.startswith("advice for LEV runs")]
    if shedding:
        assert [m.split(")")[0] for m in advice] == ["advice for LEV runs (dt", "advice for LEV runs (hinge",
                                                     "advice for LEV runs (replicas"]
    else:
        assert advice == []
