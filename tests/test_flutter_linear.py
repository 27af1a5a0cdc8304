"""Linear flutter of the typical section (published anchors) and its structural parameters."""

import math
from dataclasses import replace

import numpy as np
import pytest

from ldvm_cosim.flutter.linear import (
    aero_operators,
    flutter_exact,
    flutter_jones,
    jones_root_locus,
    jones_state_matrix,
    vg_curves,
)
from ldvm_cosim.structure.parameters import SectionParameters, hinge_fraction, pivot_fraction
from ldvm_cosim.theory.theodorsen import aero_matrix
from ldvm_cosim.theory.wagner import exponential_lift_deficiency

# Lee, Price & Wong (1999): μ = 100, a = −0.5, x_α = 0.25, r_α = 0.5, ω̄ = 0.2, undamped
LPW = SectionParameters(mu=100.0, a=-0.5, x_alpha=0.25, r_alpha2=0.25, omega_h=0.2)

# NACA Report 685-type wing–aileron: κ = 0.25, a = −0.4, c = 0.6, x_α = 0.2, r_α² = 0.25, x_β = 0,
# r_β² = 0.0012, ω_h/ω_α = 0.25, ω_β = ω_h √1.5
NACA685 = SectionParameters.from_kappa(
    0.25,
    a=-0.4,
    x_alpha=0.2,
    r_alpha2=0.25,
    omega_h=0.25,
    c=0.6,
    x_beta=0.0,
    r_beta2=0.0012,
    omega_beta=0.25 * math.sqrt(1.5),
)


# --------------------------------------------------------------------------------------------------
# Anchors
# --------------------------------------------------------------------------------------------------


def test_lee_price_wong_exact():
    r = flutter_exact(LPW)
    assert r.flutter_speed == pytest.approx(6.2566, abs=1e-3)
    assert r.frequency_ratio == pytest.approx(r.reduced_frequency * r.flutter_speed, rel=1e-12)


def test_lee_price_wong_jones():
    r = flutter_jones(LPW)
    assert r.flutter_speed == pytest.approx(6.2851, abs=1e-3)


def test_naca685_with_flap_exact():
    assert flutter_exact(NACA685).flutter_speed == pytest.approx(0.6918, abs=1e-3)


def test_naca685_without_flap_exact():
    assert flutter_exact(NACA685.without_flap()).flutter_speed == pytest.approx(1.5448, abs=1e-3)


# --------------------------------------------------------------------------------------------------
# Consistency of the two solvers and of the flutter point
# --------------------------------------------------------------------------------------------------


@pytest.mark.parametrize("params, u_max", [(LPW, 20.0), (NACA685, 5.0), (NACA685.without_flap(), 5.0)])
def test_jones_state_space_equals_k_method_with_jones_lift_deficiency(params, u_max):
    """The state-space realisation of Jones' Wagner approximation has the frequency response
    C_J(k) = 1 − Σ A_i ik/(ik + b_i): the k-method with C_J must find the same flutter point."""
    ss = flutter_jones(params, u_max=u_max)
    km = flutter_exact(params, lift_deficiency=exponential_lift_deficiency)
    assert ss.flutter_speed == pytest.approx(km.flutter_speed, rel=1e-8)
    assert ss.frequency_ratio == pytest.approx(km.frequency_ratio, rel=1e-6)


@pytest.mark.parametrize("params, u_max", [(LPW, 20.0), (NACA685, 5.0)])
def test_damped_solvers_agree(params, u_max):
    """With viscous damping the determinant solve (with C_J) and the state space must still agree,
    and damping must raise the flutter speed here."""
    damped = replace(params, zeta_h=0.02, zeta_alpha=0.02, zeta_beta=0.02 if params.has_flap else 0.0)
    ss = flutter_jones(damped, u_max=u_max)
    km = flutter_exact(damped, lift_deficiency=exponential_lift_deficiency)
    assert ss.flutter_speed == pytest.approx(km.flutter_speed, rel=1e-7)
    assert flutter_exact(damped).flutter_speed > flutter_exact(params).flutter_speed


@pytest.mark.parametrize("params", [LPW, NACA685])
def test_flutter_mode_solves_the_flutter_equation(params):
    r = flutter_exact(params)
    ops = aero_operators(params)
    om, u = r.frequency_ratio, r.flutter_speed
    total, _, _ = aero_matrix(r.reduced_frequency, ops)
    d = -(om**2) * params.mass_matrix() + params.stiffness_matrix() - u**2 / (math.pi * params.mu) * total
    assert np.linalg.norm(d @ r.mode) < 1e-8 * np.linalg.norm(d) * np.linalg.norm(r.mode)
    assert r.mode[1] == pytest.approx(1.0)


def test_vg_curves_cross_zero_at_the_flutter_point():
    r = flutter_exact(LPW, return_curves=True)
    c = r.curves
    assert c.speed.shape == c.damping.shape == c.frequency.shape == (c.k.size, 2)
    assert np.all(np.diff(c.k) < 0)
    # the branch that crosses: interpolate speed and frequency where g changes sign
    found = False
    for j in range(2):
        g = c.damping[:, j]
        idx = np.nonzero((g[:-1] < 0) & (g[1:] >= 0))[0]
        for i in idx:
            t = -g[i] / (g[i + 1] - g[i])
            speed = c.speed[i, j] + t * (c.speed[i + 1, j] - c.speed[i, j])
            freq = c.frequency[i, j] + t * (c.frequency[i + 1, j] - c.frequency[i, j])
            if abs(speed - r.flutter_speed) < 0.01:
                assert freq == pytest.approx(r.frequency_ratio, abs=0.01)
                found = True
    assert found
    # the k-method's frequencies at low speed are the (added-mass) in-vacuo ones
    low = np.sort(c.frequency[0])
    assert np.allclose(low, LPW.natural_frequencies(), rtol=0.05)
    assert vg_curves(LPW, k=[0.5, 0.1]).k.tolist() == [0.5, 0.1]


def test_jones_root_locus_at_flutter():
    r = flutter_jones(LPW, return_curves=True)
    assert r.curves.eigenvalues.shape == (r.curves.speed.size, 2)
    locus = jones_root_locus(LPW, [r.flutter_speed])
    sigma = locus.eigenvalues.real
    j = int(np.argmax(sigma[0]))
    assert abs(sigma[0, j]) < 1e-8
    assert locus.frequency[0, j] == pytest.approx(r.frequency_ratio, rel=1e-8)
    # just below the flutter speed every branch decays, just above one grows
    assert np.all(jones_root_locus(LPW, [0.99 * r.flutter_speed]).damping_ratio > 0)
    assert np.any(jones_root_locus(LPW, [1.01 * r.flutter_speed]).damping_ratio < 0)


def test_jones_state_matrix_at_low_speed_gives_structural_frequencies():
    heavy = replace(LPW, mu=1e7)
    eig = np.linalg.eigvals(jones_state_matrix(heavy, 1e-3))
    freqs = np.sort(np.abs(eig.imag[eig.imag > 1e-6]))
    assert np.allclose(freqs, heavy.natural_frequencies(), rtol=1e-5)
    with pytest.raises(ValueError):
        jones_state_matrix(LPW, 0.0)


def test_no_flutter_is_reported():
    with pytest.raises(RuntimeError):
        flutter_jones(LPW, u_max=3.0)


# --------------------------------------------------------------------------------------------------
# Structural parameters
# --------------------------------------------------------------------------------------------------


def test_converters_and_kappa():
    assert pivot_fraction(-0.5) == 0.25
    assert hinge_fraction(0.6) == 0.8
    assert NACA685.mu == pytest.approx(4.0)
    assert NACA685.kappa == pytest.approx(0.25)
    assert NACA685.pivot_fraction == pytest.approx(0.3)
    assert NACA685.hinge_fraction == pytest.approx(0.8)
    assert LPW.hinge_fraction is None
    assert NACA685.omega_beta == pytest.approx(0.25 * math.sqrt(1.5))


def test_matrices():
    p = replace(NACA685, x_beta=0.01, zeta_h=0.01, zeta_alpha=0.02, zeta_beta=0.03)
    m = p.mass_matrix()
    assert m.shape == (3, 3)
    assert np.allclose(m, m.T)
    assert np.all(np.linalg.eigvalsh(m) > 0)
    assert m[1, 2] == pytest.approx(p.r_beta2 + (p.c - p.a) * p.x_beta)
    up = p.mass_matrix(heave_up=True)
    assert up[0, 1] == -m[0, 1] and up[0, 2] == -m[0, 2] and up[1, 2] == m[1, 2]
    k = p.stiffness_matrix()
    assert np.allclose(np.diag(k), [0.25**2, 0.25, 0.0012 * p.omega_beta**2])
    c = p.damping_matrix()
    assert np.allclose(np.diag(c), [2 * 0.01 * 0.25, 2 * 0.02 * 0.25, 2 * 0.03 * 0.0012 * p.omega_beta])
    assert LPW.mass_matrix().shape == (2, 2)
    assert NACA685.without_flap().ndof == 2


def test_dimensional_properties():
    b, w, rho = 0.3, 40.0, 1.2
    d = NACA685.dimensional(b, w, rho)
    assert d.mass == pytest.approx(4.0 * math.pi * rho * b * b)
    assert d.static_moment_alpha == pytest.approx(d.mass * 0.2 * b)
    assert d.stiffness_alpha / d.inertia_alpha == pytest.approx(w**2)
    assert d.stiffness_h / d.mass == pytest.approx((0.25 * w) ** 2)
    assert d.stiffness_beta / d.inertia_beta == pytest.approx((NACA685.omega_beta * w) ** 2)
    # the non-dimensional matrices are the dimensional ones over m b² (and ω_α²)
    assert d.inertia_alpha / (d.mass * b * b) == pytest.approx(NACA685.mass_matrix()[1, 1])


@pytest.mark.parametrize(
    "bad",
    [
        dict(mu=-1.0),
        dict(r_alpha2=0.01),  # below x_α²
        dict(a=1.5),
        dict(c=0.6, r_beta2=None),
        dict(omega_h=float("nan")),
    ],
)
def test_bad_parameters_are_refused(bad):
    base = dict(mu=10.0, a=-0.5, x_alpha=0.25, r_alpha2=0.25, omega_h=0.2)
    base.update(bad)
    with pytest.raises(ValueError):
        SectionParameters(**base)


# --------------------------------------------------------------------------------------------------
# Light sections and static divergence
# --------------------------------------------------------------------------------------------------


@pytest.mark.parametrize("mu", [3.0, 10.0])
def test_exact_solver_on_light_sections_agrees_with_jones(mu):
    """μ = 3 and 10 used to fail (a pole of g = Im λ/Re λ taken for a root); the exact and the Jones
    flutter speeds of one section differ by the approximation of C(k) only (≈ 1–2 % here)."""
    p = SectionParameters(mu=mu, a=-0.5, x_alpha=0.25, r_alpha2=0.25, omega_h=0.2)
    ex, jo = flutter_exact(p), flutter_jones(p)
    assert math.isfinite(ex.flutter_speed) and ex.reduced_frequency > 0
    assert ex.flutter_speed == pytest.approx(jo.flutter_speed, rel=0.03)
    assert ex.reduced_frequency == pytest.approx(jo.reduced_frequency, rel=0.03)


def test_static_divergence_is_reported():
    """κ = 1 (μ = 1), a = −0.4, r_α² = 0.25: no flutter, divergence at U*_D² = μ r_α²/(1 + 2a) = 1.25."""
    from ldvm_cosim.flutter import divergence_speed
    from ldvm_cosim.flutter.workflow import _linear

    p = SectionParameters.from_kappa(1.0, a=-0.4, x_alpha=0.2, r_alpha2=0.25, omega_h=0.25)
    assert divergence_speed(p) == pytest.approx(math.sqrt(1.25), rel=1e-12)
    with pytest.raises(RuntimeError, match="diverges statically at U\\* = 1.11803"):
        flutter_exact(p)
    jo = flutter_jones(p)  # Jones' real eigenvalue crosses at the same speed
    assert jo.reduced_frequency == 0.0 and jo.flutter_speed == pytest.approx(math.sqrt(1.25), rel=1e-9)
    out = _linear(p, "exact")
    assert out["flutter_speed"] is None and out["instability"] == "divergence"
    assert _linear(p, "jones")["instability"] == "divergence"
    assert divergence_speed(LPW) is None  # a = −1/2: the pivot at the aerodynamic centre never diverges
    assert _linear(LPW, "exact")["instability"] == "flutter"
