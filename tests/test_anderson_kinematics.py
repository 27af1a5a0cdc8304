"""The Anderson kinematics: the exact maximum-angle-of-attack inversion, where it cannot be reached,
and the data-free checks (this project's linear theory against the paper's) that choose the
defaults and the first case's h0/c."""

import math

import numpy as np
import pytest

from ldvm_cosim.motion import anderson, lowest_max_aoa, max_aoa, motion_from_dict
from ldvm_cosim.studies.kinematics import linear_misfit, reach_limit, reading_evidence
from ldvm_cosim.studies.reference import CASES

CASE = {c.name: c for c in CASES}
A15 = math.radians(15.0)


def dense_max_aoa(kin, n=1_000_001):
    """max over a cycle of α = θ0 sin(x + ψ) − arctan(ωh0/U cos x) on n phases (independent of motion.py)."""
    x = np.linspace(0.0, 2.0 * math.pi, n)
    return float(np.max(kin.theta0 * np.sin(x + kin.psi) - np.arctan(kin.omega * kin.h0 * np.cos(x))))


@pytest.mark.parametrize("basis", ["heave", "trailing_edge"])
@pytest.mark.parametrize("psi_deg,st", [(90, 0.1), (90, 0.45), (75, 0.27), (60, 0.12), (105, 0.3), (120, 0.15)])
def test_exact_inversion_reaches_alpha0(psi_deg, st, basis):
    kin = anderson(0.75, A15, math.radians(psi_deg), st, reading="max_aoa_exact", strouhal_basis=basis)
    assert abs(dense_max_aoa(kin) - A15) < 1e-9
    assert abs(max_aoa(kin.h0, kin.theta0, kin.psi, kin.omega) - A15) < 1e-12
    # the smaller root: the pitch feathers the foil, θ0 below the one that minimises the maximum
    assert kin.theta0 <= lowest_max_aoa(kin.h0, kin.psi, kin.omega)[1]


def test_first_harmonic_reading_is_not_the_true_maximum():
    """Where the heave's arctan is far from harmonic the first-harmonic θ0 overshoots α0 = 15°: for ψ = 90°
    at St 0.45 (2 h0 basis) and for the 75° case at its headline St 0.355 (trailing-edge basis)."""
    for psi, st, basis, lo in ((90, 0.45, "heave", 16.5), (75, 0.355, "trailing_edge", 19.0)):
        kin = anderson(0.75, A15, math.radians(psi), st, reading="max_aoa", strouhal_basis=basis)
        assert math.degrees(dense_max_aoa(kin)) > lo
    # at low St both readings agree to 0.01°
    th = [anderson(0.75, A15, math.radians(75), 0.1, reading=r).theta0 for r in ("max_aoa", "max_aoa_exact")]
    assert abs(math.degrees(th[0] - th[1])) < 0.01


def test_unreachable_maximum_raises_and_says_why():
    # the 75° case at St 0.355 on the 2 h0 basis: no θ0 brings the maximum below 16.1°
    with pytest.raises(ValueError, match=r"α0 = 15.00° cannot be the maximum angle of attack.*below 16.10°"):
        anderson(0.75, A15, math.radians(75), 0.355, reading="max_aoa_exact", strouhal_basis="heave")
    kin = anderson(0.75, A15, math.radians(75), 0.355, reading="max_aoa", strouhal_basis="heave")
    g_min, _ = lowest_max_aoa(0.75, kin.psi, kin.omega)
    assert math.degrees(g_min) == pytest.approx(16.10, abs=0.01)
    # on the trailing-edge basis it is reachable up to St 0.365, not at 0.45
    anderson(0.75, A15, math.radians(75), 0.355, reading="max_aoa_exact")
    with pytest.raises(ValueError, match="trailing-edge basis.*cannot be the maximum angle of attack at St = 0.45"):
        anderson(0.75, A15, math.radians(75), 0.45, reading="max_aoa_exact")
    assert reach_limit(0.75, 15.0, 75.0, "trailing_edge") == pytest.approx(0.365, abs=0.002)


def test_defaults_and_case_files():
    kin = anderson(0.25, A15, math.radians(90), 0.254)
    assert kin.strouhal_basis == "trailing_edge" and kin.reading == "max_aoa"
    # a case file without strouhal_basis keeps the heave basis of the stored sweeps
    m = motion_from_dict({"kind": "anderson", "h0": 0.25, "alpha0_deg": 15.0, "strouhal": 0.254})
    heave = anderson(0.25, A15, math.radians(90), 0.254, strouhal_basis="heave")
    assert m.omega == heave.omega and m.alpha_amp == heave.theta0
    with pytest.raises(ValueError, match="reading"):
        anderson(0.25, A15, 1.5, 0.25, reading="max")


def test_paper_linear_theory_implies_first_harmonic_theta0_on_the_trailing_edge_basis():
    """The paper's linear-theory curves are reproduced with the first-harmonic θ0 and A the trailing
    edge's excursion: the mean relative misfit (CT, CP, η, on the points both readings reach) is
    0.016 / 0.016 / 0.010 / 0.086 for the four cases, against 0.072 / 0.015 / 0.023 / 0.214 with the
    true-maximum θ0, and 0.21 / 1.54 / 0.21 on the 2 h0 basis for the first three."""
    rows = reading_evidence(candidates=(("max_aoa", "trailing_edge"), ("max_aoa_exact", "trailing_edge"),
                                        ("max_aoa", "heave")))
    harm = np.array([r["misfit"][("max_aoa", "trailing_edge")] for r in rows])
    exact = np.array([r["misfit"][("max_aoa_exact", "trailing_edge")] for r in rows])
    heave = np.array([r["misfit"][("max_aoa", "heave")] for r in rows])
    assert harm.mean() < 0.7 * exact.mean()
    assert np.all(harm <= exact + 0.005)
    # the Strouhal basis: the trailing edge's excursion, by a factor of 10 or more in cases 1–3
    assert np.all(harm[:3] < 0.03) and np.all(heave[:3] > 0.15)


def test_first_case_label_is_075_on_the_trailing_edge_basis():
    """The α0 = 5° case's linear-theory points (labelled h0/c 0.25) fit h0/c 0.75: misfit 0.017 against
    0.20 with 0.25 (first-harmonic θ0, trailing-edge basis, all 13 points)."""
    m = {h0: linear_misfit(CASE["case1"], h0=h0)["mean"] for h0 in (0.25, 0.75)}
    assert m[0.75] < 0.03 and m[0.25] > 5 * m[0.75]
