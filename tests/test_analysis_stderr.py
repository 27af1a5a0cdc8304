"""Standard errors of the cycle means: serial correlation, the delta method for η, small samples."""

import math

import numpy as np
import pytest

from ldvm_cosim.analysis import cycle_analysis, mean_stderr, ratio_stderr

RHO = 0.6
N_CYCLES = 200
REALISATIONS = 2000


def ar1(rng, realisations, n, rho, scale=1.0):
    """Stationary AR(1) series x_i = ρ x_{i−1} + e_i (rows are independent realisations)."""
    e = scale * rng.standard_normal((realisations, n))
    x = np.empty_like(e)
    x[:, 0] = e[:, 0] / math.sqrt(1.0 - rho**2)
    for i in range(1, n):
        x[:, i] = rho * x[:, i - 1] + e[:, i]
    return x


def test_ar1_stderr_matches_the_spread_of_the_mean_and_the_iid_estimate_is_too_small():
    rng = np.random.default_rng(20261217)
    x = 0.3 + ar1(rng, REALISATIONS, N_CYCLES, RHO, scale=0.01)
    empirical = float(np.std(x.mean(axis=1), ddof=1))
    estimated = math.sqrt(np.mean([mean_stderr(row) ** 2 for row in x]))
    naive = math.sqrt(np.mean(np.var(x, axis=1, ddof=1) / N_CYCLES))
    # exact variance of the mean of a stationary AR(1) series, for scale
    exact = 0.01 / (1 - RHO) / math.sqrt(N_CYCLES)
    assert empirical == pytest.approx(exact, rel=0.05)
    assert estimated == pytest.approx(empirical, rel=0.15)
    # the iid formula misses a factor √τ = √((1 + ρ)/(1 − ρ)) = 2
    assert naive < 0.65 * empirical


def test_iid_stderr_is_the_usual_one():
    rng = np.random.default_rng(7)
    x = rng.standard_normal((REALISATIONS, 100))
    empirical = float(np.std(x.mean(axis=1), ddof=1))
    estimated = math.sqrt(np.mean([mean_stderr(row) ** 2 for row in x]))
    assert estimated == pytest.approx(empirical, rel=0.15)
    # never below the iid standard error (τ̂ >= 1)
    row = x[0]
    assert mean_stderr(row) >= np.std(row, ddof=1) / math.sqrt(row.size) * (1 - 1e-12)


def test_ratio_stderr_matches_the_spread_of_the_ratio():
    rng = np.random.default_rng(11)
    common = ar1(rng, REALISATIONS, N_CYCLES, RHO, scale=0.01)
    ct = 0.4 + common + ar1(rng, REALISATIONS, N_CYCLES, 0.3, scale=0.005)
    cp = 0.8 + 1.5 * common + ar1(rng, REALISATIONS, N_CYCLES, RHO, scale=0.01)
    eta = ct.mean(axis=1) / cp.mean(axis=1)
    empirical = float(np.std(eta, ddof=1))
    estimated = math.sqrt(np.mean([ratio_stderr(a, b) ** 2 for a, b in zip(ct, cp)]))
    assert estimated == pytest.approx(empirical, rel=0.15)
    # ignoring the (positive) covariance of CT and CP overstates the error of η
    no_cov = math.sqrt(np.mean([(mean_stderr(a) ** 2 + (a.mean() / b.mean()) ** 2 * mean_stderr(b) ** 2)
                                / b.mean() ** 2 for a, b in zip(ct, cp)]))
    assert no_cov > 1.3 * empirical


def test_exact_cases():
    assert mean_stderr(np.full(10, 0.25)) == 0.0
    assert ratio_stderr(np.full(10, 0.25), np.full(10, 0.5)) == 0.0
    assert ratio_stderr(2 * np.arange(1.0, 7.0), np.arange(1.0, 7.0)) == 0.0  # a constant ratio
    assert math.isnan(mean_stderr([1.0, 2.0, 3.0]))
    assert math.isnan(ratio_stderr([1.0, 2.0, 3.0], [1.0, 1.0, 1.0]))
    assert math.isnan(mean_stderr([1.0, 2.0, math.nan, 3.0, 4.0]))
    assert math.isnan(ratio_stderr(np.ones(5), np.zeros(5)))
    # four values, alternating: the anti-correlation is not trusted (iid floor)
    x = np.array([1.0, -1.0, 1.0, -1.0])
    assert mean_stderr(x) == pytest.approx(np.std(x, ddof=1) / 2)
    with pytest.raises(ValueError, match="unequal"):
        ratio_stderr(np.ones(4), np.ones(5))


def _history(ct_cycles, cp_cycles, per=50, period=2.0):
    """Cd and Cl ḣ that are constant within each cycle (the given per-cycle CT and CP)."""
    n = len(ct_cycles)
    t = np.arange(1, n * per + 1) * period / per
    cyc = np.minimum(np.floor((t - 1e-9) / period).astype(int), n - 1)
    zeros = np.zeros_like(t)
    return {"t": t, "cd": -np.asarray(ct_cycles)[cyc], "cl": -np.asarray(cp_cycles)[cyc], "h_dot": np.ones_like(t),
            "cm": zeros, "alpha_dot": zeros, "ch": zeros, "beta_dot": zeros}, period


def test_cycle_analysis_reports_the_stderr_of_the_chosen_cycles():
    rng = np.random.default_rng(3)
    ct = 0.3 + 0.01 * rng.standard_normal(9)
    cp = 0.6 + 0.02 * rng.standard_normal(9)
    hist, period = _history(ct, cp)
    res = cycle_analysis(hist, period, cycles=(2, 9))
    assert res.n_cycles == 8
    assert res.ct == pytest.approx(ct[1:].mean()) and res.cp == pytest.approx(cp[1:].mean())
    assert res.ct_stderr == pytest.approx(mean_stderr(ct[1:]))
    assert res.cp_stderr == pytest.approx(mean_stderr(cp[1:]))
    assert res.eta_stderr == pytest.approx(ratio_stderr(ct[1:], cp[1:]))
    assert res.as_dict()["eta_stderr"] == res.eta_stderr
    short = cycle_analysis(hist, period, cycles=(2, 4))
    assert math.isnan(short.ct_stderr) and math.isnan(short.eta_stderr)
    steady, period = _history(np.full(6, 0.3), np.full(6, 0.6))
    res = cycle_analysis(steady, period)
    assert res.ct_stderr == pytest.approx(0.0, abs=1e-15) and res.eta_stderr == pytest.approx(0.0, abs=1e-13)
