"""Kelvin's theorem and the LESP criterion, at every step of runs that shed LEVs."""

import math

import numpy as np
import pytest

from ldvm_cosim import AeroSolver, SolverConfig
from ldvm_cosim.motion import Harmonic, anderson

LESP = 0.11


def lev_motion():
    return anderson(0.75, math.radians(38.1), math.radians(75), 0.355, reading="pitch_amplitude", strouhal_basis="heave").motion()


@pytest.mark.parametrize("hinge", [None, 0.75])
def test_kelvin_and_lesp_every_step(hinge):
    solver = AeroSolver(SolverConfig(pivot=1 / 3, lesp_crit=LESP, hinge=hinge, dt=0.015))
    m = lev_motion()
    if hinge is not None:
        base = m
        m = lambda t: base(t).replace(beta=math.radians(8) * math.sin(base.omega * t),
                                      beta_dot=math.radians(8) * base.omega * math.cos(base.omega * t))
    solver.reset(m(0.0))
    n_shed = 0
    for k in range(1, 600):
        loads = solver.step(m(k * 0.015), 0.015)
        g = solver.wake.gamma
        scale = max(np.abs(g).max(), abs(loads.gamma_bound))
        assert abs(loads.gamma_bound + g.sum()) <= 1e-12 * scale, k
        if loads.lev_shed:
            n_shed += 1
            assert abs(abs(loads.lesp) - LESP) <= 1e-10, (k, loads.lesp)
        else:
            assert abs(loads.lesp) <= LESP, (k, loads.lesp)
    assert n_shed > 50  # the case does shed
    assert solver.wake.n_lev == n_shed


def test_lesp_off_never_sheds():
    solver = AeroSolver(SolverConfig(pivot=1 / 3, lesp_crit=None))
    m = lev_motion()
    for k in range(1, 200):
        loads = solver.step(m(k * 0.015), 0.015)
        assert not loads.lev_shed
    assert solver.wake.n_lev == 0


def test_lev_sign_follows_leading_edge_suction():
    """Nose-up incidence gives positive A0 and clockwise (positive) LEVs shed on the upper surface."""
    solver = AeroSolver(SolverConfig(pivot=0.25, lesp_crit=0.05))
    m = Harmonic(omega=2.0, alpha_amp=math.radians(25), alpha_phase=-math.pi / 2)  # alpha = 25 sin(2t) deg
    for k in range(1, 40):
        loads = solver.step(m(k * 0.015), 0.015)
    assert loads.lev_shed and loads.lesp > 0 and loads.gamma_lev > 0
    w = solver.wake
    lev = w.kind == 1
    x_le, z_le = solver.camber_line()[0][0], solver.camber_line()[1][0]
    a = solver.last_body.alpha
    zeta = (w.x[lev] - x_le) * math.sin(a) + (w.z[lev] - z_le) * math.cos(a)  # height above the chord line
    assert zeta[-1] > 0  # the newest LEV sits above the chord line
    assert np.all(w.gamma[lev] > 0)
