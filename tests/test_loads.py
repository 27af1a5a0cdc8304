"""Loads: the pressure integral against the flat-plate closed forms, and the steady flap."""

import math

import numpy as np
import pytest

from ldvm_cosim import AeroSolver, BodyState, SolverConfig
from ldvm_cosim.aero.chord import ChordGrid
from ldvm_cosim.aero.loads import closed_form_loads, pressure_loads


def test_pressure_integral_equals_closed_forms_on_a_flat_plate():
    """β = 0, flat plate: the pressure integral reproduces the closed forms with 11/64 to round-off
    (with 3/16, the classic coefficient, it does not)."""
    rng = np.random.default_rng(1)
    grid = ChordGrid(70, 35, (), split=True)
    a = rng.normal(size=36) * 0.1 / (1 + np.arange(36)) ** 2
    a_dot = rng.normal(size=36) * 0.1 / (1 + np.arange(36)) ** 2
    u_t = 0.05 * np.cos(grid.theta_q) + 0.02 * np.sin(3 * grid.theta_q) ** 2
    alpha, hdot, pivot = 0.2, 0.3, 0.3
    v_n = math.cos(alpha) + hdot * math.sin(alpha)
    v_t = v_n + u_t           # flat plate: η = 0
    zeros = np.zeros_like(u_t)
    p = pressure_loads(grid, a, a_dot, 0.07, v_t, zeros, zeros, alpha, 1.0, 1.0, pivot)
    c = closed_form_loads(grid, a, a_dot, 0.07, v_n, u_t, alpha, 1.0, 1.0, pivot, 11 / 64)
    for f in ("cn", "cm", "cl", "cd", "cs"):
        assert abs(getattr(p, f) - getattr(c, f)) < 1e-12, f
    c316 = closed_form_loads(grid, a, a_dot, 0.07, v_n, u_t, alpha, 1.0, 1.0, pivot, 3 / 16)
    assert abs(c316.cm - p.cm) > 1e-4


def test_steady_flap_thin_aerofoil():
    """Hinge 0.75c: A0 = α + β/3 and ∂Cl/∂β = 3.8264 per radian (quasi-steady, no wake)."""
    solver = AeroSolver(SolverConfig(hinge=0.75))
    beta = math.radians(0.01)
    a = solver.quasi_steady(BodyState(beta=beta))
    assert abs(a[0] - math.tan(beta) / 3) < 1e-12
    dcl = 2 * math.pi * (a[0] + a[1] / 2) / beta
    assert abs(dcl - 3.8264) < 5e-4
    a2 = solver.quasi_steady(BodyState(alpha=0.01, beta=beta))
    assert abs(a2[0] - (math.sin(0.01) + math.cos(0.01) * math.tan(beta) / 3)) < 1e-12


def test_steady_flat_plate_lift_is_2pi_sin_alpha_in_the_limit():
    solver = AeroSolver(SolverConfig())
    a = solver.quasi_steady(BodyState(alpha=0.1))
    assert abs(a[0] - math.sin(0.1)) < 1e-14
    assert np.all(np.abs(a[1:]) < 1e-14)


def test_dimensional_loads_scale_with_density_speed_and_chord():
    base = AeroSolver(SolverConfig(hinge=0.7))
    dim = AeroSolver(SolverConfig(hinge=0.7, chord=0.5, u_ref=20.0, rho=1.225, dt=0.015 * 0.5 / 20.0))
    scale_t = 0.5 / 20.0
    for k in range(1, 40):
        t = k * 0.015
        la = base.step(BodyState(alpha=0.05 * math.sin(t), alpha_dot=0.05 * math.cos(t), beta=0.02), 0.015)
        lb = dim.step(BodyState(alpha=0.05 * math.sin(t), alpha_dot=0.05 * math.cos(t) / scale_t, beta=0.02),
                      0.015 * scale_t)
    q = 0.5 * 1.225 * 20.0**2
    assert lb.cl == pytest.approx(la.cl, rel=1e-9)
    assert lb.cm == pytest.approx(la.cm, rel=1e-9, abs=1e-12)
    assert lb.ch == pytest.approx(la.ch, rel=1e-9, abs=1e-12)
    assert lb.lift == pytest.approx(lb.cl * q * 0.5, rel=1e-12)
    assert lb.moment == pytest.approx(lb.cm * q * 0.25, rel=1e-12)
    assert lb.hinge_moment == pytest.approx(lb.ch * q * 0.25, rel=1e-12)
