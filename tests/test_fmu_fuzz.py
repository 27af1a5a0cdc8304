"""A bounded fuzz of the aerofoil FMU through fmpy: random inputs, step sizes, rollbacks, corrupt states.

Each example restores the FMU state taken right after initialisation, then runs a random sequence
of operations on one instance (hypothesis, derandomized: the same sequences on every run):

* a normal step (inputs in the physical range, a random communication step): fmi2OK, finite outputs;
* an input refused by the documented checks (NaN, ±inf in any input; α or β beyond its limit, up
  to 1e300): fmi2Discard, a log message with status discard naming the input, the instance
  unchanged (everything but ``last_error``, once the master puts the previous inputs back);
* a step size that cannot be taken (0, < 0, NaN, inf, 1e300): fmi2Discard, the message gives it;
* a rollback: get / set and serialize / deserialize the FMU state around a step; the step taken
  again after each restore is bitwise the first one;
* corrupt state bytes (one bit flipped anywhere): fmi2SetFMUstate returns fmi2Error, the message
  says why, the instance is unchanged.

The counts are printed at the end (``pytest tests/test_fmu_fuzz.py -s``) and quoted in
docs/reliability.md. The FMU is built once per test session (``built_fmu``).
"""

from __future__ import annotations

import math
import struct
from collections import Counter

import pytest

import pythonfmu  # noqa: F401  (a test dependency: fail, never skip, when missing)
import fmpy  # noqa: F401
from fmpy.fmi1 import FMICallException
from hypothesis import HealthCheck, Phase, given, settings
from hypothesis import strategies as st

from ldvm_cosim.fmu import fmustate
from ldvm_cosim.fmu.drive import SlaveSession
from ldvm_cosim.fmu.testing import built_fmu
from ldvm_cosim.fmu.aero.variables import VARIABLES

INPUTS = ("alpha", "alpha_dot", "h", "h_dot", "beta", "beta_dot")
OUTPUTS = ("Cl", "Cd", "Cm", "Ch", "LESP", "Cn", "Cs", "gamma_bound", "lift", "drag", "moment", "hinge_moment")
PARAMS = {"hinge": 0.75, "pivot": 0.3}
LAST_ERROR = [v.name for v in VARIABLES].index("last_error")
ALPHA_LIMIT = next(v.start for v in VARIABLES if v.name == "alpha_limit")
BETA_LIMIT = next(v.start for v in VARIABLES if v.name == "beta_limit")
N_EXAMPLES = 200
DISCARD, ERROR = 2, 3


@pytest.fixture(scope="module")
def fmu(fmu_folder):
    return built_fmu(fmu_folder)


@pytest.fixture(scope="module")
def session(fmu):
    with SlaveSession(fmu, parameters=PARAMS, instance_name="fuzz") as s:
        s.initialise()
        initial = s.get_state()
        yield s, initial
        s.free_state(initial)


def _bits(x: float) -> bytes:
    return struct.pack("<d", x)


def _snapshot(s):
    """Everything the instance holds but ``last_error``: values, phase, times and the solver's bytes."""
    st_ = fmustate.from_bytes(s.serialize())
    values = list(st_.values)
    values[LAST_ERROR] = None
    return (tuple(_bits(v) if isinstance(v, float) else v for v in values), st_.phase, _bits(st_.start_time),
            _bits(st_.time), st_.solver_blob, s.time)


def _outputs(s):
    return tuple(_bits(s.get(n)) for n in OUTPUTS)


def _last(s, status):
    msgs = [m for m in s.messages if m[0] == status]
    return msgs[-1][2] if msgs else ""


_valid_inputs = st.fixed_dictionaries({
    "alpha": st.floats(-0.2, 0.2), "alpha_dot": st.floats(-0.5, 0.5), "h": st.floats(-0.2, 0.2),
    "h_dot": st.floats(-0.5, 0.5), "beta": st.floats(-0.2, 0.2), "beta_dot": st.floats(-0.5, 0.5)})
_step_size = st.sampled_from([0.005, 0.0075, 0.015, 0.02, 0.03, 0.045])
_non_finite = st.sampled_from([math.nan, math.inf, -math.inf])
_bad_input = st.one_of(
    st.tuples(st.sampled_from(INPUTS), _non_finite),
    st.tuples(st.just("alpha"), st.sampled_from([1.0001, 2.0, 1e6, 1e300]).map(lambda f: f * ALPHA_LIMIT)),
    st.tuples(st.just("alpha"), st.sampled_from([-1.0001, -1e300]).map(lambda f: f * ALPHA_LIMIT)),
    st.tuples(st.just("beta"), st.sampled_from([1.0001, -3.0, 1e300]).map(lambda f: f * BETA_LIMIT)),
)
_operation = st.one_of(
    st.tuples(st.just("step"), _valid_inputs, _step_size),
    st.tuples(st.just("bad_input"), _bad_input, _step_size),
    st.tuples(st.just("bad_step"), st.sampled_from([0.0, -0.015, math.nan, math.inf, 1e300])),
    st.tuples(st.just("rollback"), _valid_inputs, _step_size),
    st.tuples(st.just("corrupt"), st.floats(0.0, 1.0, exclude_max=True), st.integers(0, 7)),
)

COUNTS: Counter = Counter()


def _normal_step(s, inputs, h):
    s.set(**inputs)
    assert s.step(h), f"a normal step was refused: {_last(s, DISCARD)}"
    values = [s.get(n) for n in OUTPUTS]
    assert all(math.isfinite(v) for v in values), f"non-finite outputs after a normal step: {values}"
    COUNTS["inputs set"] += len(inputs)
    COUNTS["normal steps"] += 1
    return _outputs(s)


def _run(s, ops):
    inputs_now = dict.fromkeys(INPUTS, 0.0)
    for op in ops:
        kind = op[0]
        if kind == "step":
            _normal_step(s, op[1], op[2])
            inputs_now = dict(op[1])
        elif kind == "bad_input":
            (name, value), h = op[1], op[2]
            before = _snapshot(s)
            s.set(**{name: value})
            COUNTS["inputs set"] += 1
            assert not s.step(h), f"{name} = {value!r} was accepted"
            assert f"BodyState.{name} = " in _last(s, DISCARD), _last(s, DISCARD)
            assert s.get("last_error") == _last(s, DISCARD)
            s.set(**{name: inputs_now[name]})  # the master puts its previous input back
            assert _snapshot(s) == before, "a refused step changed the instance"
            COUNTS["refused inputs (fmi2Discard)"] += 1
        elif kind == "bad_step":
            h = op[1]
            before = _snapshot(s)
            assert not s.step(h), f"doStep(h={h!r}) was accepted"
            assert f"h={h!r}" in _last(s, DISCARD), _last(s, DISCARD)
            assert _snapshot(s) == before, "a refused step changed the instance"
            COUNTS["refused step sizes (fmi2Discard)"] += 1
        elif kind == "rollback":
            inputs, h = op[1], op[2]
            saved = s.get_state()
            blob = s.serialize()
            try:
                first = _normal_step(s, inputs, h)
                s.set_state(saved)
                s.set(**inputs_now)
                assert _normal_step(s, inputs, h) == first, "the step after setFMUstate differs"
                s.deserialize(blob, saved[1])
                s.set(**inputs_now)
                assert _normal_step(s, inputs, h) == first, "the step after deSerializeFMUstate differs"
            finally:
                s.free_state(saved)
            inputs_now = dict(inputs)
            COUNTS["rollbacks (get/set and serialize/deserialize)"] += 1
        elif kind == "corrupt":
            where, bit = op[1], op[2]
            before = _snapshot(s)
            bad = bytearray(s.serialize())
            bad[int(where * len(bad))] ^= 1 << bit
            with pytest.raises(FMICallException) as refused:
                s.deserialize(bytes(bad), s.time)
            assert refused.value.status == ERROR
            assert "FMU state" in _last(s, ERROR), _last(s, ERROR)
            assert _snapshot(s) == before, "a refused state changed the instance"
            COUNTS["corrupt states refused (fmi2Error)"] += 1


def test_fuzz_inputs_steps_rollbacks_and_corrupt_states(session):
    s, initial = session

    @settings(max_examples=N_EXAMPLES, deadline=None, derandomize=True, database=None,
              phases=(Phase.generate, Phase.shrink),
              suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])
    @given(ops=st.lists(_operation, min_size=3, max_size=20))
    def run(ops):
        s.set_state(initial)  # every example starts from the initialised instance at t = 0
        s.set(**dict.fromkeys(INPUTS, 0.0))
        COUNTS["examples"] += 1
        _run(s, ops)

    COUNTS.clear()
    run()
    print("\nFMU fuzz:", ", ".join(f"{k}: {v}" for k, v in COUNTS.items()))
    assert COUNTS["examples"] == N_EXAMPLES
    for key in ("normal steps", "refused inputs (fmi2Discard)", "refused step sizes (fmi2Discard)",
                "rollbacks (get/set and serialize/deserialize)", "corrupt states refused (fmi2Error)"):
        assert COUNTS[key] > 0, f"the fuzz never tried: {key}"


@pytest.mark.parametrize("start", [math.nan, math.inf, -math.inf])
def test_setup_experiment_with_non_finite_start_is_fmi2Error(fmu, start):
    with SlaveSession(fmu, instance_name="start", logging_on=False) as s:
        with pytest.raises(FMICallException) as refused:
            s.fmu.setupExperiment(startTime=start)
        assert refused.value.status == ERROR
        assert "startTime" in s.get("last_error")
        s.initialise(start_time=0.5)  # the instance is usable: a valid start time is taken
        assert s.step(0.015, alpha=0.01)
        assert math.isfinite(s.get("Cl"))


def test_section_fmu_refuses_corrupt_state_with_fmi2Error(fmu_folder):
    fmu = built_fmu(fmu_folder, model="section")
    with SlaveSession(fmu, instance_name="section") as s:
        s.initialise()
        assert s.step(0.015)
        before = s.serialize()
        bad = bytearray(before)
        bad[len(bad) // 2] ^= 0x04
        with pytest.raises(FMICallException) as refused:
            s.deserialize(bytes(bad), s.time)
        assert refused.value.status == ERROR
        assert "checksum" in _last(s, ERROR)
        assert s.serialize() != b"" and fmustate.from_bytes(
            s.serialize(), variables=_section_variables(), magic=_section_magic()).time == \
            fmustate.from_bytes(before, variables=_section_variables(), magic=_section_magic()).time
        with pytest.raises(FMICallException) as refused:
            s.fmu.setupExperiment(startTime=math.nan)  # out of place here, and refused anyway
        assert refused.value.status == ERROR


def _section_variables():
    from ldvm_cosim.fmu.section.variables import VARIABLES as V

    return V


def _section_magic():
    from ldvm_cosim.fmu.section.adapter import STATE_MAGIC

    return STATE_MAGIC


@pytest.mark.parametrize("name", ["alpha_dot", "h_dot", "beta_dot"])
def test_huge_rate_is_refused_or_gives_finite_outputs(session, name):
    """A rate beyond the solver's speed limit is refused (fmi2Discard), not stepped into NaN loads."""
    s, initial = session
    s.set_state(initial)
    s.set(**dict.fromkeys(INPUTS, 0.0))
    s.set(**{name: 1e300})
    ok = s.step(0.015)
    assert not ok
    assert all(math.isfinite(s.get(n)) for n in OUTPUTS)
