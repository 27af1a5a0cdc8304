"""Automatic choice of the averaged cycles and the periodicity check."""

import math

import numpy as np
import pytest

from ldvm_cosim.studies.cycles import count_cycles, periodic_analysis
from ldvm_cosim import SolverConfig
from ldvm_cosim.motion import Harmonic
from ldvm_cosim.simulate import simulate
from ldvm_cosim.theory.garrick import garrick_plunge


def fake_history(n_cycles=6, per=100, transient=0.2, decay=1.5, noise=0.0, seed=0):
    """Cd, Cl ḣ with a decaying start-up transient: thrust 0.3 + transient·e^(−t/decay T)."""
    rng = np.random.default_rng(seed)
    period = 2.0
    t = np.arange(1, n_cycles * per + 1) * period / per
    cyc = np.floor((t - 1e-12) / period)
    amp = transient * np.exp(-t / (decay * period)) + noise * rng.standard_normal(cyc.size) * (cyc % 2)
    w = 2 * math.pi / period
    h_dot = np.cos(w * t)
    cl = -2.0 * (0.6 + amp) * np.cos(w * t)  # mean −Cl ḣ = 0.6 + amp
    zeros = np.zeros_like(t)
    return {"t": t, "cd": -(0.3 + amp) + 0.1 * np.sin(2 * w * t), "cl": cl, "h_dot": h_dot, "cm": zeros,
            "alpha_dot": zeros, "ch": zeros, "beta_dot": zeros}, period


def test_transient_cycles_are_dropped_until_within_tolerance():
    hist, period = fake_history()
    res = periodic_analysis(hist, period, skip=1, tol=0.01)
    # per-cycle transient ≈ 0.2 e^{-k/1.5}·(1.5)(1 − e^{−1/1.5}) at cycle k: cycles 1–4 differ from the
    # last (6th) by more than 1 % of CP ≈ 0.6, cycle 5 does not
    assert res.cycles == (5, 6) and res.n_complete == 6
    assert res.periodic and res.change < 0.01
    assert res.ct == pytest.approx(0.3, abs=0.01) and res.cp == pytest.approx(0.6, abs=0.01)
    loose = periodic_analysis(hist, period, skip=1, tol=0.2)
    assert loose.cycles == (2, 6)


def test_a_run_that_is_not_periodic_is_flagged_and_averaged_after_skip():
    hist, period = fake_history(transient=0.0, noise=0.5)
    res = periodic_analysis(hist, period, skip=1, tol=0.01)
    assert not res.periodic and res.change > 0.01 and res.cycles == (2, 6)
    assert res.spread > 0.01


def test_fixed_window_and_bad_arguments():
    hist, period = fake_history()
    res = periodic_analysis(hist, period, cycles=(3, 4))
    assert res.cycles == (3, 4) and res.as_row()["first_cycle"] == 3
    assert count_cycles(hist, period) == 6
    with pytest.raises(ValueError, match="skip"):
        periodic_analysis(hist, period, skip=-1)
    with pytest.raises(ValueError, match="shorter than one period"):
        periodic_analysis(hist, 100.0)


@pytest.mark.parametrize("k", [1.0])
def test_automatic_cycles_reproduce_garrick_pure_plunge(k):
    """Garrick's CT, CP, η (pure plunge, h0/c = 0.01) from the cycles chosen automatically, with the
    time step a whole fraction of the period (as the sweeps run)."""
    motion = Harmonic.from_k(k, h_amp=0.01)
    spc = 240
    hist = simulate(SolverConfig(dt=motion.period / spc), motion, n_steps=4 * spc)
    res = periodic_analysis(hist, motion.period, skip=1, tol=0.005)
    assert res.periodic and res.cycles[1] == 4
    g = garrick_plunge(k, 0.01)
    for name in ("ct", "cp", "eta"):
        assert getattr(res, name) == pytest.approx(getattr(g, name), rel=0.005), name
