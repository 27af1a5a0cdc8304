"""No free vortex passes through the aerofoil, and heavy LEV shedding no longer blows up."""

import math

import numpy as np
import pytest

from ldvm_cosim import AeroSolver, SolverConfig, WakeManagement
from ldvm_cosim.aero.config import CLASSIC
from ldvm_cosim.motion import anderson
from ldvm_cosim.aero.penetration import PlatePose, keep_sides

X_REL = np.linspace(-1 / 3, 2 / 3, 11)  # a unit-chord flat plate pivoting at c/3


def pose(alpha=0.0, x_pivot=0.0, h=0.0, eta=None):
    return PlatePose(X_REL, np.zeros_like(X_REL) if eta is None else eta, alpha, x_pivot, h)


def test_a_vortex_that_crossed_is_mirrored_back_and_others_are_untouched():
    before, after = pose(), pose()
    x0 = np.array([0.1, 0.1, 0.9, -0.5, 0.2])
    z0 = np.array([0.01, -0.02, 0.01, 0.01, 0.03])
    x1 = np.array([0.12, 0.1, 0.9, -0.5, 0.2])
    z1 = np.array([-0.004, 0.05, -0.01, -0.01, 0.02])  # 0, 1 crossed; 2 beyond the TE; 3 ahead of the LE
    x, z, n = keep_sides(x0, z0, before, x1, z1, after)
    assert n == 2
    assert (x[0], z[0]) == pytest.approx((0.12, 0.004))
    assert (x[1], z[1]) == pytest.approx((0.1, -0.05))
    assert np.array_equal(x[2:], x1[2:]) and np.array_equal(z[2:], z1[2:])
    assert z1[0] == -0.004  # inputs unchanged


def test_a_plate_that_sweeps_over_a_vortex_leaves_it_on_its_side():
    """The plate heaves up through a vortex at rest: the vortex ends up below it, mirrored."""
    alpha = math.radians(10)
    before, after = pose(alpha, 0.0, -0.05), pose(alpha, 0.0, 0.05)
    x0, z0 = np.array([0.2]), np.array([0.0])
    over, xr, d = before.offset(x0, z0)
    assert over[0] and d[0] > 0
    x, z, n = keep_sides(x0, z0, before, x0, z0, after)
    assert n == 1
    over1, xr1, d1 = after.offset(x, z)
    _, xr_a, d_a = after.offset(x0, z0)
    assert over1[0] and d1[0] == pytest.approx(-d_a[0]) and xr1[0] == pytest.approx(xr_a[0])


def test_the_camber_line_is_the_wall():
    eta = 0.05 * (1 - (X_REL / 0.5) ** 2)  # a cambered aerofoil: the wall is the camber line, not the chord
    p = pose(eta=eta)
    xs = np.array([X_REL[3]])  # at a node, where the camber line is exact
    e = eta[3]
    x, z, n = keep_sides(xs, np.array([e + 0.01]), p, xs, np.array([e - 0.01]), p)
    assert n == 1 and z[0] == pytest.approx(e + 0.01)
    # 0.04 is above the chord line but below the camber line: the move from 0.06 crossed the wall
    assert z[0] > 0 and keep_sides(xs, np.array([e + 0.01]), p, xs, np.array([e + 0.005]), p)[2] == 0



def _numpy_keep_sides(x0, z0, before, x1, z1, after):
    """The rule in numpy, from PlatePose.offset and to_inertial."""
    over0, _, d0 = before.offset(x0, z0)
    over1, xr1, d1 = after.offset(x1, z1)
    crossed = over0 & over1 & ((d0 > 0.0) != (d1 > 0.0))
    x, z = x1.copy(), z1.copy()
    x[crossed], z[crossed] = after.to_inertial(xr1[crossed], -d1[crossed])
    return x, z, int(np.count_nonzero(crossed))


def test_the_compiled_pass_is_the_numpy_rule_bit_for_bit():
    rng = np.random.default_rng(5)
    crossings = 0
    for _ in range(40):
        x_rel = np.sort(rng.random(31)) - 1 / 3
        x_rel[0], x_rel[-1] = -1 / 3, 2 / 3
        eta = 0.05 * rng.standard_normal(31)
        before = PlatePose(x_rel, eta, rng.normal(0, 0.3), rng.normal(), rng.normal())
        after = PlatePose(x_rel, 1.01 * eta, rng.normal(0, 0.3), rng.normal(), rng.normal())
        x0 = before.x_pivot - 0.4 + 1.2 * rng.random(300)
        z0 = before.h + 0.3 * rng.standard_normal(300)
        x1 = after.x_pivot - 0.4 + 1.2 * rng.random(300)
        z1 = after.h + 0.3 * rng.standard_normal(300)
        got, want = keep_sides(x0, z0, before, x1, z1, after), _numpy_keep_sides(x0, z0, before, x1, z1, after)
        assert got[2] == want[2] and np.array_equal(got[0], want[0]) and np.array_equal(got[1], want[1])
        crossings += want[2]
    assert crossings > 1000  # the draws exercise the mirroring, not only the early exits

def heavy_shedding(scheme=None, n_steps=900):
    kin = anderson(0.75, math.radians(15), math.radians(90), 0.2, reading="pitch_amplitude", strouhal_basis="heave")
    m = kin.motion()
    dt = 2 * math.pi / kin.omega / 200
    kw = {} if scheme is None else {"scheme": scheme}
    s = AeroSolver(SolverConfig(pivot=1 / 3, lesp_crit=0.11, dt=dt, wake=WakeManagement(remove_beyond=15.0), **kw))
    s.reset(m(0.0))
    cl = []
    for k in range(1, n_steps):
        cl.append(s.step(m(k * dt), dt).cl)
    return s, np.abs(cl)


def test_heavy_lev_shedding_stays_bounded():
    """St 0.2, h0 0.75c, 15° pitch amplitude, LESP_crit 0.11: the run of the Anderson sweep whose Cl
    reached 10⁵ when vortices could cross the plate and the TEV could be placed on it."""
    s, cl = heavy_shedding()
    assert np.all(np.isfinite(cl))
    assert cl.max() / np.median(cl) < 10.0  # a few with LEV bursts; the blown-up run had 1.8e5
    # no vortex sits over the plate on a side it did not come from: every vortex over the plate is
    # at least as far from it as the mirroring leaves it (none is exactly on the wall)
    st = s._st
    p = PlatePose(s._x_rel_nodes, s._eta_af_nodes, st.body.alpha, st.x_pivot, st.body.h)
    over, _, d = p.offset(s.wake.x, s.wake.z)
    assert np.all(d[over] != 0.0)


def test_the_classic_scheme_lets_vortices_through():
    assert CLASSIC.keep_sides is False and SolverConfig().scheme.keep_sides is True
