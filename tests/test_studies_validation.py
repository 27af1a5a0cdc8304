"""Long checks of the studies (pytest -m validation): the Anderson headline efficiencies and the
flap sweep's run time on this machine."""

import math
from pathlib import Path

import numpy as np

import pytest

from ldvm_cosim import SolverConfig, WakeManagement
from ldvm_cosim.motion import anderson
from ldvm_cosim.simulate import simulate
from ldvm_cosim.studies.cycles import periodic_analysis
from ldvm_cosim.studies.reference import CASES, load_reference

pytestmark = pytest.mark.validation
EXAMPLES = Path(__file__).resolve().parent.parent / "examples" / "sweeps"


def headline_eta(case, lesp_crit, reading="max_aoa", steps_per_cycle=200, cycles=6, basis="heave"):
    """η at the case's headline St (the settings of anderson_headline.toml, or of
    anderson_te_headline.toml with ``basis="trailing_edge"``); fails on a load spike."""
    kin = anderson(case.h0, math.radians(case.alpha0_deg), math.radians(case.psi_deg), case.headline_st, reading=reading,
                   strouhal_basis=basis)
    period = 2 * math.pi / kin.omega
    spc = max(steps_per_cycle, math.ceil(period / 0.03))
    cfg = SolverConfig(pivot=1 / 3, lesp_crit=lesp_crit, dt=period / spc, wake=WakeManagement(remove_beyond=15.0))
    hist = simulate(cfg, kin.motion(), n_steps=cycles * spc)
    cl = abs(hist["cl"][spc:])
    assert cl.max() < 20 * float(np.median(cl)), "load spike: a singular step in the LEV shedding"
    return periodic_analysis(hist, period).eta


@pytest.mark.parametrize("name", ["case3", "case4",
                                  pytest.param("case2", marks=pytest.mark.xfail(
                                      strict=True, reason="on the 2 h0 basis LDVM η is 0.49 against the experiment's "
                                                          "0.58; St on the trailing edge's excursion fixes it (below)"))])
def test_anderson_headline_within_008_of_experiment(name):
    """α0 as the maximum angle of attack, LESP_crit 0.19 (the study's choice), St on 2 h0: |η − η_exp| ≤ 0.08."""
    case = next(c for c in CASES if c.name == name)
    exp = load_reference().at(case, "eta", "experiment", case.headline_st)
    assert abs(headline_eta(case, 0.19) - exp) <= 0.08


@pytest.mark.parametrize("name", ["case2", "case3", "case4"])
def test_anderson_headline_on_the_trailing_edge_basis_within_008(name):
    """The same with St = f A/U on the trailing edge's peak-to-peak excursion: all three α0 = 15° cases."""
    case = next(c for c in CASES if c.name == name)
    exp = load_reference().at(case, "eta", "experiment", case.headline_st)
    assert abs(headline_eta(case, 0.19, basis="trailing_edge") - exp) <= 0.08


def test_pitch_amplitude_reading_underestimates_the_experiment():
    """The 2016 reading (α0 as the pitch amplitude) falls well short at case 4 even without LEVs
    (0.63 against 0.855). (With LEV shedding it falls further, but those runs sometimes hit the
    solver's singular LEV steps: see docs/studies/README.md.)"""
    case = next(c for c in CASES if c.name == "case4")
    exp = load_reference().at(case, "eta", "experiment", case.headline_st)
    assert headline_eta(case, None, reading="pitch_amplitude") < exp - 0.2


def test_flap_sweep_runs_in_ten_minutes(tmp_path):
    """The 960-run flap sweep, local runner, all cores: at most 600 s wall."""
    from ldvm_cosim.sweep import load_sweep, run_sweep

    rep = run_sweep(load_sweep(EXAMPLES / "flap.toml"), tmp_path / "flap.csv", progress=False)
    print(rep.summary())
    assert rep.ran == 960 and rep.failed == 0
    assert rep.wall_s <= 600.0
