"""The step contract: one code path, bitwise continuation through get/set state, sub-stepping,
and bad input refused with the state left untouched."""

import math

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from ldvm_cosim import AeroSolver, BodyState, SolverConfig
from ldvm_cosim.aero.kinematics import hermite_states
from ldvm_cosim.motion import Harmonic
from ldvm_cosim.simulate import simulate

CFG = SolverConfig(pivot=1 / 3, hinge=0.75, lesp_crit=0.11, dt=0.015)
MOTION = Harmonic(omega=1.5, alpha_amp=math.radians(30), alpha_phase=0.3, h_amp=0.5, h_phase=-math.pi / 2,
                  beta_amp=math.radians(10), beta_phase=1.0)


def drive(solver, k0, k1, dt=0.015):
    out = []
    for k in range(k0, k1):
        out.append(solver.step(MOTION(k * dt), dt))
    return out


def test_prescribed_run_equals_manual_steps():
    hist = simulate(CFG, MOTION, n_steps=150)
    solver = AeroSolver(CFG)
    solver.reset(MOTION(0.0))
    loads = drive(solver, 1, 151)
    for name in ("cl", "cd", "cm", "ch", "lesp", "gamma_bound"):
        assert np.array_equal(hist[name], np.array([getattr(l, name) for l in loads])), name


def test_state_roundtrip_is_bitwise():
    a = AeroSolver(CFG)
    a.reset(MOTION(0.0))
    drive(a, 1, 120)
    blob = a.get_state()
    assert isinstance(blob, bytes)
    ref = drive(a, 120, 220)

    b = AeroSolver(CFG)            # a fresh solver, restored from bytes
    b.set_state(blob)
    got = drive(b, 120, 220)
    assert [l.as_dict() for l in got] == [l.as_dict() for l in ref]
    for f in ("x", "z", "gamma", "kind", "birth"):
        assert np.array_equal(getattr(a.wake, f), getattr(b.wake, f)), f
    assert a.get_state() == b.get_state()

    a.set_state(blob)              # roll back the same solver and redo
    again = drive(a, 120, 220)
    assert [l.as_dict() for l in again] == [l.as_dict() for l in ref]


def test_set_state_refuses_other_configuration():
    a = AeroSolver(CFG)
    drive(a, 1, 5)
    b = AeroSolver(CFG.replace(lesp_crit=0.2))
    with pytest.raises(ValueError, match="different configuration"):
        b.set_state(a.get_state())
    with pytest.raises(ValueError, match="magic"):
        b.set_state(b"not a state at all")


def test_substepping_uses_hermite_interpolation():
    """A step of 4·dt equals four steps through the cubic Hermite states between the two ends."""
    a, b = AeroSolver(CFG), AeroSolver(CFG)
    for s in (a, b):
        s.reset(MOTION(0.0))
        drive(s, 1, 30)
    big = 4 * 0.015
    t1 = a.time + big
    start = a.last_body
    la = a.step(MOTION(t1), big)
    for s_body in hermite_states(start, MOTION(t1), big, 4):
        lb = b.step(s_body, big / 4)
    assert la.as_dict() == lb.as_dict()
    assert a.step_count == b.step_count == 33


def test_hermite_interpolation_is_cubic_exact():
    p = lambda t: (0.3 - 0.2 * t + 0.5 * t**2 - 0.1 * t**3, -0.2 + t - 0.3 * t**2)
    y0, d0 = p(1.0)
    y1, d1 = p(1.6)
    states = hermite_states(BodyState(alpha=y0, alpha_dot=d0), BodyState(alpha=y1, alpha_dot=d1), 0.6, 3)
    for j, s in enumerate(states, start=1):
        y, d = p(1.0 + 0.2 * j)
        assert abs(s.alpha - y) < 1e-14 and abs(s.alpha_dot - d) < 1e-13


FIELDS = ("alpha", "alpha_dot", "h", "h_dot", "beta", "beta_dot")
bad_value = st.sampled_from([math.nan, math.inf, -math.inf])


@settings(max_examples=40, deadline=None)
@given(field=st.sampled_from(FIELDS), value=bad_value)
def test_non_finite_input_is_refused_and_state_untouched(field, value):
    solver = _warm_solver()
    before = solver.get_state()
    body = MOTION(solver.time + 0.015).replace(**{field: value})
    with pytest.raises(ValueError, match=f"BodyState.{field}"):
        solver.step(body, 0.015)
    assert solver.get_state() == before


@settings(max_examples=30, deadline=None)
@given(field=st.sampled_from(["alpha", "beta"]), excess=st.floats(1e-6, 10.0), sign=st.sampled_from([-1, 1]))
def test_absurd_angles_are_refused(field, excess, sign):
    solver = _warm_solver()
    before = solver.get_state()
    limit = {"alpha": CFG.alpha_limit, "beta": CFG.beta_limit}[field]
    body = MOTION(solver.time + 0.015).replace(**{field: sign * (limit + excess)})
    with pytest.raises(ValueError, match=f"BodyState.{field}.*limit"):
        solver.step(body, 0.015)
    assert solver.get_state() == before


@settings(max_examples=30, deadline=None)
@given(dt=st.one_of(st.floats(max_value=0.0), st.sampled_from([math.nan, math.inf, -math.inf])))
def test_bad_dt_is_refused(dt):
    solver = _warm_solver()
    before = solver.get_state()
    with pytest.raises(ValueError, match="dt"):
        solver.step(MOTION(solver.time + 0.015), dt)
    assert solver.get_state() == before


def test_overshooting_substep_is_refused_whole():
    """Interpolated sub-states are checked before anything moves."""
    solver = _warm_solver()
    before = solver.get_state()
    lim = CFG.alpha_limit
    body = BodyState(alpha=lim * 0.99, alpha_dot=200.0)  # Hermite overshoots beyond the limit
    with pytest.raises(ValueError, match="interpolated sub-step"):
        solver.step(body, 0.15)
    assert solver.get_state() == before


@pytest.mark.parametrize("kw,match", [
    (dict(hinge=1.5), "hinge"), (dict(hinge=0.0), "hinge"), (dict(hinge=math.nan), "hinge"),
    (dict(dt=0.0), "dt"), (dict(dt=-1.0), "dt"), (dict(lesp_crit=-0.1), "lesp_crit"),
    (dict(n_nodes=4), "n_nodes"), (dict(n_fourier=80), "n_fourier"), (dict(pivot=math.inf), "pivot"),
    (dict(foil="NACA2012X"), "foil"), (dict(scheme="fancy"), "scheme"), (dict(chord=0.0), "chord"),
])
def test_bad_configuration_names_the_field(kw, match):
    with pytest.raises((ValueError, FileNotFoundError), match=match):
        AeroSolver(SolverConfig(**kw))


_WARM = {}


def _warm_solver():
    if "blob" not in _WARM:
        s = AeroSolver(CFG)
        s.reset(MOTION(0.0))
        drive(s, 1, 60)
        _WARM["blob"] = s.get_state()
    s = AeroSolver(CFG)
    s.set_state(_WARM["blob"])
    return s
