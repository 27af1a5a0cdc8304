"""Property-based: random sequences of valid, invalid and extreme inputs, random time steps and
random rollbacks through the public API. Bounded (fixed number of examples, derandomized)."""

from __future__ import annotations

import math

import collections

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from ldvm_cosim import AeroSolver, BodyState, SolverConfig

CONFIG = SolverConfig(lesp_crit=0.15, hinge=0.75)
FIELDS = ("alpha", "alpha_dot", "h", "h_dot", "beta", "beta_dot")

normal = st.floats(-0.3, 0.3)
extreme = st.one_of(st.sampled_from([math.nan, math.inf, -math.inf, 1e300, -1e300, 10**400, "0.1", True, None,
                                     5e-324, 1e-300]), st.floats(allow_nan=True, allow_infinity=True))
dts = st.one_of(st.just(0.015), st.floats(1e-4, 0.06), st.sampled_from([5e-324, 1e-100, 1e-12, 1e-6, 1e308, 0.0,
                                                                         -0.015, math.nan, math.inf]))
COUNTS = collections.Counter()  # what the sequences did (printed with -s; docs/reliability.md)


@pytest.fixture(scope="module", autouse=True)
def _report_counts():
    yield
    print("\nproperty-based solver suite:", dict(sorted(COUNTS.items())))


operation = st.one_of(
    st.tuples(st.just("step"), st.fixed_dictionaries({f: normal for f in FIELDS}), dts),
    st.tuples(st.just("bad"), st.sampled_from(FIELDS + ("u",)), extreme),
    st.tuples(st.just("save")), st.tuples(st.just("rollback")))


@settings(max_examples=150, deadline=None, derandomize=True, suppress_health_check=[HealthCheck.too_slow])
@given(st.lists(operation, min_size=1, max_size=25))
def test_random_sequences_keep_every_promise(ops):
    s = AeroSolver(CONFIG)
    saved = None
    for op in ops:
        before = s.get_state()
        if op[0] == "step" or op[0] == "bad":
            if op[0] == "step":
                values, dt = op[1], op[2]
                make = lambda: BodyState(**values)  # noqa: E731
            else:
                values, dt = {op[1]: op[2]}, 0.015
                make = lambda: BodyState(**values)  # noqa: E731
            COUNTS["inputs tried"] += 1
            try:
                loads = s.step(make(), dt)
            except ValueError as exc:
                named = str(exc).startswith(("BodyState.", "step: dt", "step: interpolated sub-step"))
                assert named, str(exc)
                assert s.get_state() == before  # a refusal changes nothing
                COUNTS["refused, named, state unchanged"] += 1
                continue
            except FloatingPointError:
                assert s.get_state() == before  # a failure changes nothing either
                COUNTS["solver failures, state unchanged"] += 1
                continue
            assert all(math.isfinite(v) for v in (loads.cl, loads.cd, loads.cm, loads.ch, loads.lesp))
            COUNTS["steps with finite loads"] += 1
        elif op[0] == "save":
            saved = before
        elif saved is not None:  # rollback to the saved state (continuing bitwise: the test below)
            s.set_state(saved)
            assert s.get_state() == saved
            COUNTS["rollbacks"] += 1


@settings(max_examples=40, deadline=None, derandomize=True)
@given(st.lists(st.tuples(st.fixed_dictionaries({f: normal for f in FIELDS}), dts), min_size=2, max_size=12))
def test_a_rollback_continues_bitwise(steps):
    s = AeroSolver(CONFIG)
    results, states = [], []
    for values, dt in steps:
        states.append(s.get_state())
        try:
            results.append(s.step(BodyState(**values), dt))
        except (ValueError, FloatingPointError):
            results.append(None)
    k = len(steps) // 2
    s.set_state(states[k])
    COUNTS["rollbacks continued bitwise"] += 1
    for (values, dt), want in zip(steps[k:], results[k:]):
        try:
            got = s.step(BodyState(**values), dt)
        except (ValueError, FloatingPointError):
            got = None
        assert got == want
