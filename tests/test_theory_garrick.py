"""Garrick's propulsion results and the mean input power / thrust of harmonic motions."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from ldvm_cosim.theory.garrick import garrick_plunge, harmonic_lesp, mean_input_power, mean_thrust
from ldvm_cosim.theory.theodorsen import harmonic_loads, theodorsen_function


def test_garrick_plunge_formulas():
    k, h0 = 0.7, 0.2
    c = theodorsen_function(k)
    g = garrick_plunge(k, h0)
    assert g.ct == pytest.approx(4 * math.pi * k**2 * h0**2 * abs(c) ** 2, rel=1e-14)
    assert g.cp == pytest.approx(4 * math.pi * k**2 * h0**2 * c.real, rel=1e-14)
    assert g.eta == pytest.approx(abs(c) ** 2 / c.real, rel=1e-14)
    assert g.eta == pytest.approx(g.ct / g.cp, rel=1e-14)


def test_garrick_plunge_limits_and_arrays():
    assert garrick_plunge(1e-6, 0.1).eta == pytest.approx(1.0, abs=1e-5)
    assert garrick_plunge(500.0, 0.1).eta == pytest.approx(0.5, abs=1e-3)
    k = np.array([0.1, 0.5, 2.0])
    g = garrick_plunge(k, 0.25)
    assert g.ct.shape == (3,)
    assert np.all(np.diff(g.eta) < 0)  # efficiency falls with frequency
    assert np.all(g.ct <= g.cp)


def _time_average(k, loads, alpha, h, beta, n=4000):
    """Brute-force mean of −(Cl ḣ + Cm α̇ + Ch β̇) over one period (c = U = 1, ω = 2k)."""
    w = 2 * k
    t = np.linspace(0.0, 2 * math.pi / w, n, endpoint=False)
    e = np.exp(1j * w * t)
    p = (loads.cl * e).real * (1j * w * h * e).real + (loads.cm_pivot * e).real * (1j * w * alpha * e).real
    if loads.ch is not None:
        p = p + (loads.ch * e).real * (1j * w * beta * e).real
    return -p.mean()


@pytest.mark.parametrize("k, h0, phase", [(0.1, 0.3, 0.0), (0.5, 0.1, 1.2), (1.5, 0.05, -2.0)])
def test_pure_plunge_power_is_garrick(k, h0, phase):
    for pivot in (0.0, 0.25, 0.6):
        loads = harmonic_loads(k, h0=h0, phase_h=phase, pivot=pivot)
        assert mean_input_power(k, loads) == pytest.approx(garrick_plunge(k, h0).cp, rel=1e-12)
    # and the triple form, amplitudes given explicitly
    triple = (loads.cl, loads.cm_pivot, None)
    assert mean_input_power(k, triple, h0=h0, phase_h=phase) == pytest.approx(garrick_plunge(k, h0).cp, rel=1e-12)


@pytest.mark.parametrize("k, h0", [(0.2, 0.5), (0.8, 0.1), (3.0, 0.02)])
def test_pure_plunge_thrust_is_garrick_and_all_suction(k, h0):
    assert mean_thrust(k, h0=h0) == pytest.approx(garrick_plunge(k, h0).ct, rel=1e-12)


def test_power_matches_a_time_average_with_flap():
    k = 0.65
    loads = harmonic_loads(k, alpha0=0.1, h0=0.2, beta0=0.3, phase_alpha=1.3, phase_beta=-0.7, pivot=0.3, hinge=0.75, moment_about=0.0)
    brute = _time_average(k, loads, loads.alpha, loads.h, loads.beta)
    assert mean_input_power(k, loads) == pytest.approx(brute, rel=1e-10)
    # the flap does work: leaving its term out changes the answer
    no_flap_term = mean_input_power(k, (loads.cl, loads.cm_pivot, None), alpha0=0.1, h0=0.2, phase_alpha=1.3)
    assert abs(no_flap_term - brute) > 1e-3


def test_feathering_pitch_lowers_power():
    """Pitch leading heave by 90° (nose down on the up-stroke, h up) unloads the foil."""
    k, h0 = 0.5, 0.5
    plunge = mean_input_power(k, harmonic_loads(k, h0=h0, pivot=1 / 3))
    pitched = harmonic_loads(k, h0=h0, alpha0=0.3, phase_h=-math.pi / 2, phase_alpha=0.0, pivot=1 / 3)
    assert mean_input_power(k, pitched) < plunge


@settings(max_examples=60, deadline=None)
@given(
    k=st.floats(0.02, 4.0),
    alpha0=st.floats(0.0, 0.3),
    h0=st.floats(0.0, 1.0),
    phase=st.floats(0.0, 2 * math.pi),
    pivot=st.floats(-0.5, 1.5),
)
def test_wake_energy_is_never_negative(k, alpha0, h0, phase, pivot):
    """CP − CT is the energy left in the wake per unit time: never negative in linear theory."""
    loads = harmonic_loads(k, alpha0=alpha0, h0=h0, phase_alpha=phase, pivot=pivot)
    cp = mean_input_power(k, loads)
    ct = mean_thrust(k, alpha0=alpha0, h0=h0, phase_alpha=phase, pivot=pivot)
    assert cp - ct >= -1e-12 * max(1.0, abs(cp))


def test_pitch_about_quarter_chord_power_and_thrust():
    """Pure pitch about c/4: the lagged lift acts at the pivot, CP = πk²α0²/2 exactly; at low k the
    plate makes drag, at high k thrust (η → 1/2 at k → ∞, like plunge)."""
    for k in (0.1, 0.5, 2.0):
        cp = mean_input_power(k, harmonic_loads(k, alpha0=1.0))
        assert cp == pytest.approx(math.pi * k**2 / 2, rel=1e-12)
    assert mean_thrust(0.2, alpha0=1.0) < 0
    assert mean_thrust(3.0, alpha0=1.0) > 0
    k = 200.0
    assert mean_thrust(k, alpha0=1.0) / mean_input_power(k, harmonic_loads(k, alpha0=1.0)) == pytest.approx(0.5, abs=0.01)


def test_lesp_steady_flap_is_alpha_plus_beta_over_three():
    assert harmonic_lesp(0.0, alpha0=0.1, beta0=0.3, hinge=0.75) == pytest.approx(0.2, abs=1e-14)
    with pytest.raises(ValueError):
        harmonic_lesp(0.5, beta0=0.1)
