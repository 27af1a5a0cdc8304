"""Flutter in the time domain: the identification of growth rates, limit cycles, and the coupled
LDVM + typical section against Theodorsen.

Default suite: the analysis on synthetic signals (exact answers), and short coupled runs (a few
seconds each). ``pytest -m validation``: the flutter speeds of the NACA-685-type and Lee–Price–Wong
sections within 3 % of exact Theodorsen, the wake management, the step convergence and the limit
cycle (minutes each).
"""

import math

import numpy as np
import pytest

from ldvm_cosim import BodyState
from ldvm_cosim.aero.config import WakeManagement
from ldvm_cosim.coupling import CouplingDiverged, CouplingHistory
from ldvm_cosim.flutter import flutter_exact
from ldvm_cosim.flutter.time_domain import (coupled_run, find_flutter_speed, growth_rate, limit_cycle,
                                            log_decrement, modal_fit, suggested_time_step)
from ldvm_cosim.structure import SectionParameters

LPW = SectionParameters(mu=100.0, a=-0.5, x_alpha=0.25, r_alpha2=0.25, omega_h=0.2)
NACA685 = SectionParameters.from_kappa(0.25, a=-0.4, x_alpha=0.2, r_alpha2=0.25, omega_h=0.25, c=0.6,
                                       x_beta=0.0, r_beta2=0.0012, omega_beta=0.25 * math.sqrt(1.5))
NACA685_2DOF = NACA685.without_flap()
LCO = SectionParameters(mu=20.0, a=-0.3, x_alpha=0.05, r_alpha2=0.25, omega_h=1.0)


pytestmark = pytest.mark.usefixtures("one_numba_thread")  # tests/conftest.py


def synthetic_history(t, h, alpha, beta=None, dt=None):
    cols = {name: np.zeros_like(t) for name in ("alpha_dot", "h_dot", "beta_dot", "cl", "lesp", "n_lev",
                                                "lev_shed", "iterations", "converged")}
    cols.update(t=t, h=h, alpha=alpha, beta=np.zeros_like(t) if beta is None else beta)
    return CouplingHistory(cols, BodyState(), "synthetic", dt or float(t[1] - t[0]))


# ------------------------------------------------------------------ analysis on exact signals


def test_modal_fit_recovers_damped_modes_from_several_channels():
    t = np.arange(0, 60, 0.05)
    lam1, lam2, lam3 = -0.02 + 0.9j, 0.01 + 0.4j, -0.3
    y = np.array([
        np.real(1.0 * np.exp(lam1 * t) + (0.3 - 0.2j) * np.exp(lam2 * t)) + 0.1 * np.exp(lam3 * t),
        np.real((0.2 + 0.5j) * np.exp(lam1 * t) + 0.8 * np.exp(lam2 * t)),
    ])
    fit = modal_fit(t, y, omega_alpha=1.0, order=5)
    lam = fit.eigenvalues
    for target in (lam1, lam2):
        assert np.min(np.abs(lam - target)) < 1e-8
    assert np.min(np.abs(lam - lam3)) < 1e-6
    assert fit.fit_error < 1e-8


def test_log_decrement_of_a_damped_sinusoid():
    t = np.arange(0, 80, 0.01)
    y = 0.3 + np.exp(-0.015 * t) * np.cos(0.7 * t + 0.4)
    sigma, omega = log_decrement(t, y - 0.3)
    assert sigma == pytest.approx(-0.015, rel=2e-3)
    assert omega == pytest.approx(0.7, rel=1e-4)


def test_growth_rate_picks_the_least_stable_oscillatory_mode_in_units_of_omega_alpha():
    wa = 2.0
    t = np.arange(0, 80, 0.04)
    alpha = 0.01 * (np.exp(0.004 * wa * t) * np.cos(0.95 * wa * t)
                    + 0.5 * np.exp(-0.05 * wa * t) * np.cos(0.3 * wa * t))
    h = 0.5 * 0.02 * np.exp(0.004 * wa * t) * np.sin(0.95 * wa * t)
    g = growth_rate(synthetic_history(t, h, alpha), wa, semichord=0.5, skip=0.0)
    assert g.sigma == pytest.approx(0.004, abs=1e-7)
    assert g.frequency == pytest.approx(0.95, abs=1e-7)
    assert g.damping_ratio == pytest.approx(-0.004 / abs(0.004 + 0.95j), rel=1e-5)


def test_limit_cycle_amplitude_frequency_and_settling():
    wa = 2.0 / 0.934
    t = np.arange(0, 200, 0.015)
    omega = 1.03 * wa
    steady = synthetic_history(t, 0.02 * np.sin(omega * t), 0.001 + math.radians(6) * np.sin(omega * t))
    lc = limit_cycle(steady, 0.934, cycles=6)
    assert lc.alpha_amplitude == pytest.approx(math.radians(6), rel=1e-4)
    assert lc.alpha_mean == pytest.approx(0.001, abs=1e-5)
    assert lc.frequency_ratio == pytest.approx(1.03, rel=1e-6)
    assert lc.reduced_frequency == pytest.approx(omega * 0.5, rel=1e-6)
    assert lc.h_amplitude == pytest.approx(0.02, rel=1e-4)
    assert lc.settled
    growing = synthetic_history(t, 0 * t, 0.01 * np.exp(0.01 * t) * np.sin(omega * t))
    assert not limit_cycle(growing, 0.934).settled


def test_suggested_time_step_in_reduced_terms():
    lin = flutter_exact(NACA685_2DOF)
    dt = suggested_time_step(NACA685_2DOF, lin.flutter_speed, lin.reduced_frequency, k_dt=0.02)
    assert dt == pytest.approx(0.02 / lin.reduced_frequency)
    # the structural limit: period of the fastest in-vacuo mode π U*/Ω_max over 60 steps
    dt2 = suggested_time_step(NACA685_2DOF, 0.1, 0.001)
    assert dt2 == pytest.approx(math.pi * 0.1 / max(NACA685_2DOF.natural_frequencies()) / 60)


# ------------------------------------------------------------------ short coupled runs


def test_coupled_flutter_of_the_naca685_section_without_flap_is_bracketed_near_theodorsen():
    """Explicit master, coarse step (k dt = 0.04), two runs: stable at 0.96 U*_F, unstable at 1.04 U*_F,
    and the zero of the interpolated growth rate within 3 % of exact theory. A sign or scaling
    error in the coupling (h up, the moments, b = c/2, ω_α = 2U/(cU*)) moves it far away."""
    lin = flutter_exact(NACA685_2DOF)
    dt = 0.04 / lin.reduced_frequency
    duration = 8 * math.pi / lin.reduced_frequency
    sig = []
    for f in (0.96, 1.04):
        hist, sec = coupled_run(NACA685_2DOF, f * lin.flutter_speed, dt=dt, duration=duration, master="explicit")
        g = growth_rate(hist, sec.omega_alpha)
        assert g.log_decrement_sigma == pytest.approx(g.sigma, abs=1e-3)
        assert g.frequency == pytest.approx(lin.frequency_ratio, rel=0.03)
        sig.append(g.sigma)
    assert sig[0] < 0 < sig[1]
    u_f = lin.flutter_speed * (0.96 + 0.08 * sig[0] / (sig[0] - sig[1]))
    assert u_f == pytest.approx(lin.flutter_speed, rel=0.03)


def test_light_flap_explicit_master_blows_up_implicit_master_converges():
    """The NACA-685 flap (r_β² = 0.0012) is light against its apparent mass: the staggered scheme
    is unstable whatever the step (measured: it blows up within 60 steps at k dt = 0.04, 0.02,
    0.01); the implicit master converges in every step."""
    lin = flutter_exact(NACA685)
    u = lin.flutter_speed
    for kdt in (0.04, 0.01):
        with pytest.raises(CouplingDiverged) as info:
            coupled_run(NACA685, u, dt=kdt / lin.reduced_frequency, duration=400 * kdt / lin.reduced_frequency,
                        master="explicit")
        assert info.value.step < 100
    dt = 0.04 / lin.reduced_frequency
    hist, _ = coupled_run(NACA685, u, dt=dt, duration=300 * dt, master="implicit")
    assert len(hist) == 300 and hist.unconverged_steps == 0
    assert np.max(np.abs(hist["beta"])) < 0.05 and np.max(np.abs(hist["alpha"])) <= 0.0101


def test_implicit_master_rolls_back_the_ldvm_and_records_accepted_steps_only(tmp_path):
    from ldvm_cosim.recording import Recorder, read_recording

    recorders = []

    def wrap(solver):
        rec = Recorder(solver, tmp_path / "lco.mcap", snapshot_every=25)
        recorders.append(rec)
        return rec

    hist, _ = coupled_run(LCO, 0.934, dt=0.015, duration=120 * 0.015, initial=BodyState(alpha=math.radians(20)),
                          master="implicit", lesp_crit=0.11, aero_wrapper=wrap)
    recorders[0].close()
    assert recorders[0].solver.step_count == 120
    assert hist.mean_iterations > 1.5 and hist.unconverged_steps == 0
    assert np.nansum(hist["lev_shed"]) > 0                      # LEVs shed from 20 degrees
    run = read_recording(tmp_path / "lco.mcap")
    assert len(run.steps.cl) == 120
    assert np.array_equal(np.asarray(run.steps.cl), hist["cl"])   # the replayed step gives the same loads
    assert np.allclose(np.asarray(run.steps.alpha), hist["alpha"], rtol=0, atol=1e-15)


# ------------------------------------------------------------------ validation (long)


@pytest.mark.validation
@pytest.mark.parametrize("params, master", [(NACA685, "implicit"), (NACA685_2DOF, "implicit"),
                                            (NACA685_2DOF, "explicit")])
def test_naca685_time_domain_flutter_speed_within_3_percent(params, master):
    r = find_flutter_speed(params, master=master)
    assert r.converged
    assert r.flutter_speed == pytest.approx(r.linear.flutter_speed, rel=0.03)
    assert r.frequency_ratio == pytest.approx(r.linear.frequency_ratio, rel=0.03)


@pytest.mark.validation
def test_lee_price_wong_flutter_speed_within_3_percent_and_the_wake_management_does_not_change_it():
    plain = find_flutter_speed(LPW, master="explicit", keep_histories=False)
    managed = find_flutter_speed(LPW, master="explicit", keep_histories=False,
                                 wake=WakeManagement(merge_beyond=20.0, remove_beyond=400.0))
    assert plain.flutter_speed == pytest.approx(6.2566, rel=0.03)
    assert managed.flutter_speed == pytest.approx(plain.flutter_speed, rel=0.003)


@pytest.mark.validation
@pytest.mark.parametrize("master", ["explicit", "implicit"])
def test_growth_rate_at_the_exact_flutter_speed_tends_to_zero_as_the_step_shrinks(master):
    lin = flutter_exact(NACA685_2DOF)
    sig = []
    for kdt in (0.04, 0.02, 0.01):
        dt = kdt / lin.reduced_frequency
        hist, sec = coupled_run(NACA685_2DOF, lin.flutter_speed, dt=dt, duration=8 * math.pi / lin.reduced_frequency,
                                master=master)
        sig.append(growth_rate(hist, sec.omega_alpha).sigma)
    assert sig[0] < sig[1] < sig[2] < 0
    assert abs(sig[1]) / abs(sig[2]) > 1.5        # first order in dt, like the aerofoil's phase error
    assert abs(2 * sig[2] - sig[1]) < 0.25 * abs(sig[0])   # Richardson: near zero


@pytest.mark.validation
def test_flat_plate_with_lev_shedding_settles_on_a_limit_cycle():
    from ldvm_cosim.flutter.workflow import run_limit_cycle

    hist, lc, _ = run_limit_cycle(LCO, 0.934, lesp_crit=0.11, alpha0=math.radians(10.0), duration=600.0,
                                  master="explicit", progress=False)
    # measured (docs/flutter): 20.6 deg at omega/omega_alpha = 1.027, settled from t = 350 c/U
    assert lc.settled
    assert np.nansum(hist["lev_shed"]) > 0
    assert 15.0 < math.degrees(lc.alpha_amplitude) < 25.0
    assert 0.95 < lc.frequency_ratio < 1.1
