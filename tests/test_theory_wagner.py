"""Wagner and Küssner indicial functions: published anchors, limits, approximations, causality."""

import math

import numpy as np
import pytest
from scipy.integrate import quad

from ldvm_cosim.theory.theodorsen import theodorsen_function
from ldvm_cosim.theory.wagner import (
    KUSSNER_SEARS,
    WAGNER_JONES,
    exponential_indicial,
    exponential_lift_deficiency,
    kussner,
    sears_function,
    wagner,
)


@pytest.mark.parametrize(
    "s, phi", [(1.0, 0.60061), (2.0, 0.66929), (5.0, 0.78820), (10.0, 0.87504), (20.0, 0.93665)]
)
def test_wagner_exact_anchors(s, phi):
    assert abs(wagner(s) - phi) < 1e-4


def test_wagner_limits_shape_and_monotonic():
    assert wagner(0.0) == pytest.approx(0.5, abs=1e-12)
    assert wagner(1e-4) == pytest.approx(0.5, abs=1e-3)
    assert wagner(-1.0) == 0.0
    assert wagner(2000.0) > 0.999
    s = np.linspace(0.0, 40.0, 81).reshape(9, 9)
    phi = wagner(s)
    assert phi.shape == (9, 9)
    assert np.all(np.diff(phi.ravel()) > 0)


def test_jones_differs_from_exact_by_about_one_percent():
    s = np.concatenate([np.linspace(0.0, 5.0, 26), np.linspace(6.0, 200.0, 40)])
    exact = wagner(s)
    jones = wagner(s, method="jones")
    rel = np.abs(jones - exact) / exact
    assert rel.max() < 0.011  # measured: 1.07 % near s = 0.75
    assert rel.max() > 0.005  # the two are genuinely different functions
    assert jones[0] == pytest.approx(0.5, abs=1e-12)


def test_jones_closed_form():
    s = np.array([0.0, 1.0, 3.0])
    expected = 1 - 0.165 * np.exp(-0.0455 * s) - 0.335 * np.exp(-0.3 * s)
    assert np.allclose(wagner(s, method="jones"), expected, atol=1e-15)
    assert np.allclose(exponential_indicial(s, WAGNER_JONES), expected, atol=1e-15)


def test_jones_lift_deficiency_approximates_theodorsen():
    k = np.geomspace(0.01, 10, 50)
    cj = exponential_lift_deficiency(k)
    assert exponential_lift_deficiency(0.0) == 1.0
    assert abs(exponential_lift_deficiency(1e6) - 0.5) < 1e-5
    assert np.max(np.abs(cj - theodorsen_function(k))) < 0.02


def _cosine_inversion(response, terms, s):
    """The other inversion of a causal step response: x(s) = x_a(s) + (2/π)∫ Im[H − H_a] cos(ks)/k dk.

    It agrees with the sine inversion used by the package only if the response is causal, so it tests
    the reference point (gust at the leading edge) as well as the numerics.
    """

    def f(k):
        return (response(k) - exponential_lift_deficiency(k, terms)).imag / k

    # Im[H − H_a]/k ~ ln k at k → 0: plain adaptive quadrature (no end-point evaluation) there
    near = sum(quad(lambda k: f(k) * math.cos(k * s), lo, hi, limit=200)[0] for lo, hi in ((0.0, 1e-3), (1e-3, 0.1)))
    head = quad(f, 0.1, 2.0, weight="cos", wvar=s, limit=200)[0]
    tail = quad(f, 2.0, np.inf, weight="cos", wvar=s, limlst=100)[0]
    return float(exponential_indicial(s, terms)) + 2.0 / math.pi * (near + head + tail)


@pytest.mark.parametrize("s", [0.5, 3.0, 12.0, 100.0])
def test_wagner_sine_and_cosine_inversions_agree(s):
    assert wagner(s) == pytest.approx(_cosine_inversion(theodorsen_function, WAGNER_JONES, s), abs=1e-6)


@pytest.mark.parametrize("s", [0.5, 3.0, 12.0])
def test_kussner_sine_and_cosine_inversions_agree(s):
    def gust_le(k):
        return sears_function(k) * np.exp(-1j * k)

    assert kussner(s) == pytest.approx(_cosine_inversion(gust_le, KUSSNER_SEARS, s), abs=1e-7)


def test_kussner_limits():
    assert kussner(0.0) == 0.0
    assert kussner(-2.0) == 0.0
    assert kussner(2000.0) > 0.999
    # initial growth as the gust penetrates: ψ ≈ √(2s)/π (from S(k)e^{−ik} ≈ e^{−iπ/4}/√(2πk))
    s = 1e-3
    assert kussner(s) == pytest.approx(math.sqrt(2 * s) / math.pi, rel=0.02)
    s = np.linspace(0.0, 30.0, 31)
    assert np.all(np.diff(kussner(s)) > 0)


def test_kussner_against_approximations():
    s = np.linspace(0.0, 30.0, 61)
    exact = kussner(s)
    # R. T. Jones' three-term fit
    jones3 = 1 - 0.236 * np.exp(-0.058 * s) - 0.513 * np.exp(-0.364 * s) - 0.171 * np.exp(-2.42 * s)
    assert np.max(np.abs(exact[1:] - jones3[1:])) < 0.015
    # Sears' two-term approximation is rough near the gust entry (ψ grows like √s there)
    sears = kussner(s, method="sears")
    assert np.allclose(sears, exponential_indicial(s, KUSSNER_SEARS))
    assert np.max(np.abs(exact - sears)) < 0.1
    assert np.max(np.abs(exact[s >= 5] - sears[s >= 5])) < 0.035


def test_sears_function_limits():
    assert sears_function(0.0) == pytest.approx(1.0)
    k = 50.0
    assert abs(sears_function(k) * np.exp(-1j * k) - np.exp(-1j * math.pi / 4) / math.sqrt(2 * math.pi * k)) < 2e-3


def test_unknown_method_is_refused():
    with pytest.raises(ValueError):
        wagner(1.0, method="garrick")
    with pytest.raises(ValueError):
        kussner(1.0, method="jones")
    with pytest.raises(ValueError):
        wagner(np.inf)
