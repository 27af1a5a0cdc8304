"""Every input to the solver is refused with a ValueError naming it, or honoured; a refusal, or a
failure, leaves the state as it was; a very short step is merged into the next."""

from __future__ import annotations

import math

import numpy as np
import pytest

from ldvm_cosim import AeroSolver, BodyState, SolverConfig
from ldvm_cosim.aero.solver import MIN_STEP_FRACTION, SPEED_LIMIT
from ldvm_cosim.aero.statefile import pack


def _motion(t: float) -> BodyState:
    return BodyState(alpha=0.05 + 0.25 * math.sin(1.3 * t), alpha_dot=0.325 * math.cos(1.3 * t),
                     h=0.2 * math.sin(t), h_dot=0.2 * math.cos(t))


def _run(dts, cfg=SolverConfig(lesp_crit=0.12)):
    s = AeroSolver(cfg)
    t, out = 0.0, []
    for dt in dts:
        t += dt
        out.append(s.step(_motion(t), dt))
    return s, out


@pytest.mark.parametrize("dt", [1e308, 10**400, -1.0, 0.0, math.nan, math.inf, "0.015", None, True, 1j])
def test_a_bad_dt_is_a_value_error_naming_dt_and_changes_nothing(dt):
    s, _ = _run([0.015] * 3)
    before = s.get_state()
    with pytest.raises(ValueError, match="step: dt"):
        s.step(_motion(0.06), dt)
    assert s.get_state() == before


@pytest.mark.parametrize("field", ["alpha", "alpha_dot", "h", "h_dot", "beta", "beta_dot", "u"])
@pytest.mark.parametrize("value", ["0.1", b"0", True, np.bool_(True), 1 + 0j, 10**400, [0.1], object()])
def test_a_field_that_is_not_a_real_number_is_refused_where_the_state_is_made(field, value):
    with pytest.raises(ValueError, match=f"BodyState.{field} = "):
        BodyState(**{field: value})


@pytest.mark.parametrize("field", ["alpha_dot", "h_dot", "beta_dot", "u"])
def test_a_rate_beyond_the_speed_limit_is_refused(field):
    s, _ = _run([0.015] * 3)
    before = s.get_state()
    with pytest.raises(ValueError, match=f"BodyState.{field} = .*exceeds the limit"):
        s.step(BodyState(**{field: 2 * SPEED_LIMIT}), 0.015)
    assert s.get_state() == before
    s.step(BodyState(**{field: 0.5 * SPEED_LIMIT if field != "u" else 1.0}), 0.015)  # within: honoured


def test_numpy_and_integer_inputs_become_plain_floats_and_keep_no_reference():
    a = np.array(0.05)
    b = BodyState(alpha=a, h=np.float32(0.25), h_dot=1)
    assert all(type(v) is float for v in (b.alpha, b.h, b.h_dot))
    s = AeroSolver(SolverConfig())
    s.step(b, 0.015)
    a[...] = 0.7  # the caller's object changes after the step
    ref = AeroSolver(SolverConfig())
    ref.step(BodyState(alpha=0.05, h=float(np.float32(0.25)), h_dot=1.0), 0.015)
    assert s.get_state() == ref.get_state()


def test_every_load_is_a_plain_python_number():
    _, loads = _run([0.015] * 3)
    for name, value in loads[-1].as_dict().items():
        assert type(value) in (float, int, bool), (name, type(value))


@pytest.mark.parametrize("tiny", [5e-324, 1e-100, 1e-12])
def test_a_step_far_shorter_than_dt_is_merged_into_the_next(tiny):
    """0.015, tiny, 0.015: the loads of the last step are those of 0.015, 0.015 to round-off (the
    merged step ends ``tiny`` later); the short step returns the last integrated loads."""
    s, with_tiny = _run([0.015, tiny, 0.015, 0.015])
    _, without = _run([0.015, 0.015, 0.015])
    assert with_tiny[1].cl == with_tiny[0].cl and with_tiny[1].time == 0.015 + tiny
    for a, b in zip(with_tiny[2:], without[1:]):
        assert abs(a.cl - b.cl) <= 1e-9 + 1e3 * tiny, (a.cl, b.cl)
        assert abs(a.cm - b.cm) <= 1e-9 + 1e3 * tiny
    assert math.isclose(s.time, 0.045 + tiny, rel_tol=0, abs_tol=1e-15)


def test_a_short_step_is_honoured_by_the_next_and_rolls_back_bitwise():
    """1e-6 (below the merge bound) then normal steps: finite loads close to the run without it
    (the time shift of 1e-6 alone), and a state saved between the two continues bitwise."""
    assert 1e-6 < MIN_STEP_FRACTION * 0.015
    s, out = _run([0.015, 1e-6])
    blob = s.get_state()
    a = s.step(_motion(0.030001), 0.015)
    s.set_state(blob)
    b = s.step(_motion(0.030001), 0.015)
    assert a == b
    _, ref = _run([0.015, 0.015])
    assert abs(a.cl - ref[1].cl) < 1e-4, (a.cl, ref[1].cl)


def test_a_first_step_that_is_too_short_gives_finite_loads_and_is_merged():
    s = AeroSolver(SolverConfig())
    loads = s.step(_motion(1e-9), 1e-9)
    assert math.isfinite(loads.cl) and s.step_count == 0 and s.time == 1e-9
    s.step(_motion(0.015 + 1e-9), 0.015)
    assert s.step_count == 1


def test_corrupt_or_old_state_bytes_are_refused_and_the_state_is_kept():
    s, _ = _run([0.015] * 5)
    blob = s.get_state()
    rng = np.random.default_rng(3)
    for _ in range(200):
        bad = bytearray(blob)
        bad[int(rng.integers(len(bad)))] ^= 1 << int(rng.integers(8))
        with pytest.raises(ValueError, match="state"):
            s.set_state(bytes(bad))
        assert s.get_state() == blob
    for bad in (blob[:-1], blob + b"\0", b"", b"LDVMST01" + blob[8:]):
        with pytest.raises(ValueError, match="state"):
            s.set_state(bad)
    old = b"LDVMST01" + pack({}, {}, {})[36:]  # a format-1 state: the payload with the old magic
    with pytest.raises(ValueError, match="format 1"):
        s.set_state(old)
    assert s.get_state() == blob
