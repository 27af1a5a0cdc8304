"""The Anderson 75° case scaled down in amplitude tends to linear theory; at full amplitude it does not."""

import math

import pytest

from ldvm_cosim.studies.amplitude_scaling import (linear_point, reading_error_difference, run_motion, scaled_motion,
                                                  with_profile_drag)
from ldvm_cosim.studies.reference import CASES

CASE4 = CASES[3]  # h0/c = 0.75, α0 = 15°, ψ = 75°


def test_small_amplitude_ldvm_matches_linear_theory_term_by_term():
    m, kin = scaled_motion(CASE4, 0.355, s=0.01)
    r = run_motion(m, cycles=5, average=3)
    lin = linear_point(m)
    s2 = 0.01 ** 2
    assert math.degrees(kin.theta0) == pytest.approx(37.47, abs=0.01)
    assert r.n_lev == 0
    assert r.ct / s2 == pytest.approx(lin["ct"] / s2, rel=0.01)
    assert r.cp / s2 == pytest.approx(lin["cp"] / s2, rel=0.01)
    assert r.suction == pytest.approx(lin["suction"], rel=0.01)
    assert r.tilt == pytest.approx(lin["tilt"], rel=0.01)
    assert r.a0_amp == pytest.approx(lin["a0_amp"], rel=0.01)


def test_full_amplitude_suction_falls_below_linear_theory():
    m, _ = scaled_motion(CASE4, 0.355, s=1.0)
    r = run_motion(m, cycles=5, average=3)
    lin = linear_point(m)
    # the exact kinematics (θ0 = 37.5°, ḣ/U up to 1.1) halve the mean suction and cut CT by about 30 %
    assert r.suction < 0.6 * lin["suction"]
    assert r.ct < 0.8 * lin["ct"]


def test_the_small_angle_scheme_is_the_exact_one_at_small_angles_and_not_at_large():
    from ldvm_cosim.studies.amplitude_scaling import run_motion, scaled_motion
    from ldvm_cosim.studies.reference import CASES

    case = [c for c in CASES if c.psi_deg == 75.0][0]
    small, _ = scaled_motion(case, 0.355, 0.01)
    exact, lin = run_motion(small, cycles=3, average=1), run_motion(small, cycles=3, average=1, linearised=True)
    assert lin.ct == pytest.approx(exact.ct, rel=2e-3) and lin.cp == pytest.approx(exact.cp, rel=2e-3)
    large, _ = scaled_motion(case, 0.355, 1.0)
    assert run_motion(large, cycles=3, average=1, linearised=True).ct > 1.4 * run_motion(large, cycles=3, average=1).ct


def test_a_profile_drag_shifts_only_the_thrust_and_reruns_the_summary():
    nan = math.nan
    # (St, experiment, LDVM, stderr, inviscid model): the LDVM 0.02 above the experiment everywhere
    e = {"CT": [(0.08, 0.04, 0.06, 0.0, nan), (0.2, 0.2, 0.22, 0.0, 0.25)],
         "CP": [(0.08, 0.1, 0.12, 0.0, nan), (0.2, 0.4, 0.5, 0.0, 0.42)]}
    d = with_profile_drag(e, 0.02)
    assert d["err_CT"] == pytest.approx(0.0, abs=1e-12)
    assert d["err_CT_model_range"] == pytest.approx(0.0, abs=1e-12)
    assert d["inv_CT"] == pytest.approx(0.25)  # the paper's model is not shifted
    assert d["CP"] == e["CP"] and d["err_CP"] == pytest.approx((0.2 + 0.25) / 2)
    assert e["CT"][0][2] == 0.06  # the input is left as it was
    with pytest.raises(ValueError, match="cd0"):
        with_profile_drag(e, -0.01)


def test_the_reading_error_makes_an_error_difference_uncertain_and_is_reproducible():
    nan = math.nan
    # inside the model's range the LDVM is 5 % high at both points, the model 5 % low and 15 % high
    e = {"CT": [(0.08, 0.05, 0.09, 0.0, nan), (0.2, 0.2, 0.21, 0.0, 0.19), (0.3, 0.4, 0.42, 0.0, 0.46)]}
    exact = reading_error_difference(e, 0.0)
    assert exact["difference"] == pytest.approx(0.05 - 0.10, abs=1e-12) and exact["sd"] == 0.0
    assert exact["points"] == 2 and exact["p_no_worse"] == 1.0
    noisy = reading_error_difference(e, 0.01, samples=4000, seed=3)
    assert noisy == reading_error_difference(e, 0.01, samples=4000, seed=3)
    assert 0.005 < noisy["sd"] < 0.1 and 0.0 < noisy["p_no_worse"] < 1.0
    assert reading_error_difference(e, 0.02, samples=4000, seed=3)["sd"] > noisy["sd"]
    for bad in (-0.01, math.inf, nan):
        with pytest.raises(ValueError, match="reading error"):
            reading_error_difference(e, bad)
