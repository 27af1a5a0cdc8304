"""The Anderson study: reference data, linear theory, the h0/c label, the sign of the pitch power,
the NACA 0012 camber line, and the efficiency at the headline points."""

import math

import numpy as np
import pytest

from ldvm_cosim import SolverConfig
from ldvm_cosim.motion import anderson
from ldvm_cosim.simulate import simulate
from ldvm_cosim.studies.anderson import label_check
from ldvm_cosim.studies.cycles import periodic_analysis
from ldvm_cosim.studies.linear import anderson_linear, energy_check, heave_pitch_linear
from ldvm_cosim.studies.reference import CASES, load_reference
from ldvm_cosim.theory.garrick import garrick_plunge

CASE = {c.name: c for c in CASES}


def test_reference_data_is_complete():
    ref = load_reference()
    assert len(ref.rows) == 248
    for case in CASES:
        for q in ("CT", "CP", "eta"):
            for src in ("experiment", "inviscid_numerical", "linear_theory"):
                st, v = ref.curve(case, q, src)
                assert len(st) >= 3 and np.all(np.diff(st) >= 0)
    # the experiment's efficiency at the headline points
    assert ref.at(CASE["case3"], "eta", "experiment", 0.27) == pytest.approx(0.770, abs=0.005)
    assert ref.at(CASE["case4"], "eta", "experiment", 0.355) == pytest.approx(0.855, abs=0.005)
    assert math.isnan(ref.at(CASE["case3"], "eta", "experiment", 0.9))
    with pytest.raises(ValueError, match="quantity"):
        ref.curve(CASE["case3"], "Cl", "experiment")


def test_linear_theory_reduces_to_garrick_in_pure_plunge():
    g = garrick_plunge(0.6, 0.1)
    r = heave_pitch_linear(0.6, 0.1, 0.0, 0.0)
    assert r.ct == pytest.approx(g.ct, rel=1e-10) and r.cp == pytest.approx(g.cp, rel=1e-10)
    assert r.cp_pitch == 0.0


def test_input_power_sign_energy_conservation():
    """With CP = −(Cl ḣ + Cm α̇) no motion makes more thrust power than it is given (η < 1); with the
    2016 study's +Cm α̇ some do, so that sign is wrong."""
    chk = energy_check(np.linspace(0.1, 3.0, 12))
    assert chk["min_margin"]["project"] > 0
    assert chk["min_margin"]["2016"] < -0.5
    case4 = anderson_linear(0.75, 15, 75, 0.355)
    assert case4.eta < 1 < case4.eta_2016  # the 75° case at its headline St: η > 1 with the 2016 sign


def test_first_case_label_linear_theory_needs_h0_075():
    """The α0 = 5° case's linear-theory points are reproduced with h0/c = 0.75, not the label's 0.25."""
    dev = label_check(CASE["case1"], st_max=0.31)   # mean relative deviation, CT, CP and η
    assert dev[0.75] < 0.08 and dev[0.25] > 0.5
    # the second case's label (0.25) is the right one (its low-St points decide: θ0 is small there)
    dev2 = label_check(CASE["case2"], st_max=0.11)
    assert dev2[0.25] < 0.02 and dev2[0.75] > 0.3


def test_naca0012_is_a_flat_plate_for_thin_aerofoil_theory():
    """NACA 0012 has no camber: the LDVM, which uses only the camber line, gives bitwise the same run."""
    kin = anderson(0.75, math.radians(15), math.radians(90), 0.27, strouhal_basis="heave")
    runs = {}
    for foil in ("flat", "NACA0012"):
        cfg = SolverConfig(foil=foil, pivot=1 / 3, lesp_crit=0.11, dt=2 * math.pi / kin.omega / 100)
        runs[foil] = simulate(cfg, kin.motion(), n_steps=150)
    for col in ("cl", "cd", "cm", "lesp", "n_lev"):
        assert np.array_equal(runs["flat"][col], runs["NACA0012"][col]), col
    assert runs["flat"]["n_lev"][-1] > 0  # the comparison includes LEV shedding


def test_headline_case3_quick():
    """Third case (0.75, 15°, 90°) at St 0.27, α0 as the maximum angle of attack, coarse but quick:
    η within 0.08 of the experiment's 0.77 (the study's target)."""
    kin = anderson(0.75, math.radians(15), math.radians(90), 0.27, reading="max_aoa",
                   strouhal_basis="heave")
    period = 2 * math.pi / kin.omega
    hist = simulate(SolverConfig(pivot=1 / 3, dt=period / 100), kin.motion(), n_steps=300)
    res = periodic_analysis(hist, period)
    assert abs(res.eta - 0.770) < 0.08
    # the 2016 reading (α0 as the pitch amplitude) underestimates it
    kin16 = anderson(0.75, math.radians(15), math.radians(90), 0.27, reading="pitch_amplitude",
                     strouhal_basis="heave")
    h16 = simulate(SolverConfig(pivot=1 / 3, dt=period / 100, lesp_crit=0.19), kin16.motion(), n_steps=300)
    assert periodic_analysis(h16, period).eta < res.eta - 0.1


def test_trailing_edge_excursion_and_the_strouhal_basis():
    from ldvm_cosim.motion import trailing_edge_excursion

    assert trailing_edge_excursion(0.25, 0.0, math.pi / 2, 1 / 3) == pytest.approx(0.5, rel=1e-6)
    assert trailing_edge_excursion(0.0, 0.3, 0.0, 1 / 3) == pytest.approx(2 * (2 / 3) * math.sin(0.3), rel=1e-6)
    for psi in (90.0, 75.0):
        kin = anderson(0.25, math.radians(15), math.radians(psi), 0.254, strouhal_basis="trailing_edge")
        f = kin.omega / (2 * math.pi)
        assert f * trailing_edge_excursion(0.25, kin.theta0, kin.psi, 1 / 3) == pytest.approx(0.254, rel=1e-10)
        assert kin.omega < anderson(0.25, math.radians(15), math.radians(psi), 0.254, strouhal_basis="heave").omega  # A_TE > 2 h0
    with pytest.raises(ValueError, match="strouhal_basis"):
        anderson(0.25, 0.2, 1.5, 0.25, strouhal_basis="wake")


def test_second_case_matches_the_paper_on_the_trailing_edge_basis():
    """Case 2 (0.25, 15°, 90°) at St 0.254, α0 the maximum angle of attack, LEV off, coarse (100 steps
    a cycle): with St on the trailing edge's excursion, CT, CP and η agree with the experiment
    (0.273, 0.466, 0.583); with St on 2 h0, CT and CP come out about twice as large."""
    ref = load_reference()
    case = next(c for c in CASES if c.name == "case2")
    exp = {q: ref.at(case, Q, "experiment", 0.254) for q, Q in (("ct", "CT"), ("cp", "CP"), ("eta", "eta"))}
    res = {}
    for basis in ("trailing_edge", "heave"):
        kin = anderson(0.25, math.radians(15), math.radians(90), 0.254, strouhal_basis=basis)
        period = 2 * math.pi / kin.omega
        hist = simulate(SolverConfig(pivot=1 / 3, dt=period / 100), kin.motion(), n_steps=400)
        res[basis] = periodic_analysis(hist, period)
    te = res["trailing_edge"]
    assert te.ct == pytest.approx(exp["ct"], rel=0.1) and te.cp == pytest.approx(exp["cp"], rel=0.1)
    assert abs(te.eta - exp["eta"]) < 0.08
    assert res["heave"].ct > 1.6 * exp["ct"] and res["heave"].cp > 1.8 * exp["cp"]
