"""The solver against linear theory: Theodorsen (with Garrick's flap terms), Wagner, Garrick.

Small amplitude (1 degree, h0/c = 0.01), LEV shedding off, N = 70, dt = 0.015 unless said; first
harmonic of the last of >= 4 cycles; the error measure of ``ldvm_cosim.validation.cases``.
"""

import math

import pytest

from ldvm_cosim.validation.cases import WAGNER_S, garrick_case, harmonic_case, wagner_at, wagner_case

DEG = math.radians(1.0)

# published anchors, per radian, pitch about c/4
PITCH_CL = {0.1: 5.3197 - 0.2457j, 0.5: 3.8377 + 2.5023j, 1.0: 2.4486 + 5.9009j}
WAGNER_EXACT = {1.0: 0.60061, 2.0: 0.66929, 5.0: 0.78820, 10.0: 0.87504, 20.0: 0.93665}


@pytest.mark.parametrize("k", [0.5, 1.0])
def test_pitch_about_quarter_chord(k):
    r = harmonic_case(k, alpha0=DEG, pivot=0.25, dt=0.015)
    # the theory module reproduces the published anchor; the solver is compared with both
    assert abs(r.ref.cl / DEG - PITCH_CL[k]) < 2e-4 * abs(PITCH_CL[k])
    err = r.errors
    assert err["cl"] <= 0.005, err
    assert err["cm"] <= 0.01, err


@pytest.mark.validation
def test_pitch_about_quarter_chord_k01():
    r = harmonic_case(0.1, alpha0=DEG, pivot=0.25, dt=0.015)
    assert abs(r.ref.cl / DEG - PITCH_CL[0.1]) < 2e-4 * abs(PITCH_CL[0.1])
    err = r.errors
    assert err["cl"] <= 0.005, err
    assert err["cm"] <= 0.01, err


def test_plunge_k05():
    r = harmonic_case(0.5, h0=0.01, pivot=0.25, dt=0.015)
    err = r.errors
    assert err["cl"] <= 0.005, err
    assert err["cm"] <= 0.01, err


def test_flap_only_k393_first_order_convergence():
    """Flap only, hinge 0.75c on a chord node (N = 70), moments about 0.2c, k = 3.93."""
    coarse = harmonic_case(3.93, beta0=DEG, pivot=0.2, hinge=0.75, dt=0.015, cycles=6)
    fine = harmonic_case(3.93, beta0=DEG, pivot=0.2, hinge=0.75, dt=0.0075, cycles=6)
    # published Cl anchor: beta = 5 deg cos wt gives Cl = 0.01233 + 0.42473i
    assert abs(coarse.ref.cl * math.radians(5.0) / DEG - (0.01233 + 0.42473j)) < 2e-4
    e1, e2 = coarse.errors, fine.errors
    assert e1["cl"] <= 0.015 and e1["cm"] <= 0.02 and e1["ch"] <= 0.035, e1
    for name in ("cl", "cm", "ch"):
        assert e2[name] <= 0.5 * e1[name], (name, e1, e2)


def test_wagner_impulsive_start():
    s, ratio, exact = wagner_case(alpha=DEG, s_max=20.0, dt=0.015)
    got = wagner_at(s, ratio)
    for sv, g in zip(WAGNER_S, got):
        assert abs(g - WAGNER_EXACT[sv]) <= 0.002 * WAGNER_EXACT[sv], (sv, g)


@pytest.mark.parametrize("k,dt", [pytest.param(0.2, 0.015, marks=pytest.mark.validation), (0.5, 0.015),
                                  (1.0, 0.0075)])
def test_garrick_plunge_propulsion(k, dt):
    """Cycle analysis of a pure plunge against Garrick (1936). At k = 1 the step is 0.0075 (209 steps
    a cycle at 0.015 leave CP 0.54 % high; 419 give 0.2 %). k = 0.2 (four long cycles) is in the
    validation suite; k = 0.5 and 1 stay in the default one."""
    r = garrick_case(k, h0=0.01, cycles=4, dt=dt)
    for name in ("ct", "cp", "eta"):
        assert abs(r[name] - r[name + "_ref"]) <= 0.005 * abs(r[name + "_ref"]), (name, r[name], r[name + "_ref"])
