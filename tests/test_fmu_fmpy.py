"""The FMU under fmpy gives the loads of the Python API, and its FMU state rolls back and serialises.

Which input the FMU sees: fmpy's simulate_fmu sets the inputs interpolated at the START of each
communication step, the FMU reads them as the state at the END. The main comparison therefore uses
``end_of_step_inputs`` (the table that makes fmpy hand over the state at t + h), and a second test
shows the one-step lag of a plain table against the Python API fed the lagged states.
"""

import numpy as np
import pytest

import pythonfmu  # noqa: F401  (a test dependency: fail, never skip, when missing)
import fmpy as fmpy

from ldvm_cosim import SolverConfig  # noqa: E402
from ldvm_cosim.fmu.drive import (  # noqa: E402
    SlaveSession,
    communication_times,
    end_of_step_inputs,
    start_of_step_inputs,
)
from ldvm_cosim.fmu.testing import built_fmu, harmonic_motion, reference_run  # noqa: E402

OUTPUTS = ["Cl", "Cd", "Cm", "Ch", "LESP", "n_tev"]
PARAMS = {"hinge": 0.75, "pivot": 0.3, "dt": 0.015}
CONFIG = SolverConfig(hinge=0.75, pivot=0.3, dt=0.015)


@pytest.fixture(scope="module")
def fmu(fmu_folder):
    return built_fmu(fmu_folder)


def _simulate(fmu, times, table, params=PARAMS):
    h = times[1] - times[0]
    return fmpy.simulate_fmu(str(fmu), start_time=float(times[0]), stop_time=float(times[-1]), output_interval=h,
                             input=table, start_values=params, output=OUTPUTS)


def _rows(result):
    return np.array([[float(r[n]) for n in OUTPUTS] for r in result])


@pytest.mark.parametrize("h", [0.015, 0.045])  # one solver step, and three sub-steps, per communication step
def test_simulate_fmu_matches_python_api(fmu, h):
    times = communication_times(0.0, h, int(round(2.4 / h)))
    motion = harmonic_motion(times)
    result = _simulate(fmu, times, end_of_step_inputs(times, **motion))
    assert np.array_equal(result["time"], times)
    got = _rows(result)
    assert np.all(got[0] == 0.0)  # outputs are zero before the first step (documented choice)
    want = np.array(reference_run(CONFIG, times, motion), dtype=float)
    assert got.shape[0] - 1 == want.shape[0]
    np.testing.assert_allclose(got[1:], want, rtol=0, atol=1e-12)
    assert got[-1, OUTPUTS.index("n_tev")] == round(times[-1] / 0.015)


@pytest.mark.parametrize("h", [0.015, 0.045])
def test_gust_velocity_input_matches_python_api_bit_for_bit(fmu, h):
    """The ``gust_velocity`` input is ``AeroSolver.step``'s ``gust`` at the end of the step (also over
    sub-steps): the same loads as the Python API, to the bit."""
    times = communication_times(0.0, h, int(round(1.8 / h)))
    motion = harmonic_motion(times)
    motion["gust_velocity"] = 0.05 * (1.0 - np.cos(np.pi * np.clip(times - 0.1, 0.0, 1.0)))
    result = _simulate(fmu, times, end_of_step_inputs(times, **motion))
    got = _rows(result)
    want = np.array(reference_run(CONFIG, times, motion), dtype=float)
    np.testing.assert_array_equal(got[1:], want)
    calm = np.array(reference_run(CONFIG, times, harmonic_motion(times)), dtype=float)
    assert np.abs(want[:, 0] - calm[:, 0]).max() > 1e-3  # the gust shows in Cl


def test_plain_table_lags_one_step(fmu):
    """With a plain table, doStep(t_k, h) sees the motion at t_k: the Python API fed the states at
    t_k for the step ending at t_{k+1} (and the state at t_0 twice) gives the same loads."""
    h = 0.03
    times = communication_times(0.0, h, 60)
    motion = harmonic_motion(times)
    got = _rows(_simulate(fmu, times, start_of_step_inputs(times, **motion)))
    lagged = {n: np.concatenate([[v[0]], v[:-1]]) for n, v in motion.items()}
    want = np.array(reference_run(CONFIG, times, lagged), dtype=float)
    np.testing.assert_allclose(got[1:], want, rtol=0, atol=1e-12)
    honest = np.array(reference_run(CONFIG, times, motion), dtype=float)
    assert np.max(np.abs(got[1:, 0] - honest[:, 0])) > 1e-4  # the lag is visible


def _drive(session, times, motion, k0, k1):
    out = []
    for k in range(k0, k1):
        inputs = {n: float(v[k + 1]) for n, v in motion.items()}
        assert session.step(times[k + 1] - times[k], **inputs), session.messages[-1:]
        out.append(session.get(*OUTPUTS))
    return out


def test_rollback_reproduces_a_step_exactly(fmu):
    times = communication_times(0.0, 0.03, 40)
    motion = harmonic_motion(times, alpha0=0.2, omega=2.0)
    with SlaveSession(fmu, parameters=PARAMS) as s:
        s.initialise(**{n: float(v[0]) for n, v in motion.items()})
        _drive(s, times, motion, 0, 20)
        saved = s.get_state()
        first = _drive(s, times, motion, 20, 25)
        s.set_state(saved)
        # an implicit-coupling master would try another guess, then roll back again
        assert s.step(0.03, alpha=0.3, alpha_dot=1.0)
        s.set_state(saved)
        second = _drive(s, times, motion, 20, 25)
        s.free_state(saved)
    assert first == second  # bitwise


def test_serialised_state_continues_identically_in_a_fresh_instance(fmu):
    times = communication_times(0.0, 0.03, 30)
    motion = harmonic_motion(times)
    with SlaveSession(fmu, parameters=PARAMS, instance_name="first") as s:
        s.initialise(**{n: float(v[0]) for n, v in motion.items()})
        _drive(s, times, motion, 0, 15)
        blob = s.serialize()
        t15 = s.time
        expected = _drive(s, times, motion, 15, 30)
    assert blob[:8] == b"LDVMFMU1"
    # a fresh instance with DEFAULT parameters: the state carries the configuration
    with SlaveSession(fmu, instance_name="second") as s2:
        s2.initialise()
        s2.deserialize(blob, t15)
        assert s2.get("hinge") == 0.75 and s2.get("pivot") == 0.3
        assert _drive(s2, times, motion, 15, 30) == expected


def test_state_before_initialisation_round_trips(fmu):
    with SlaveSession(fmu) as s:
        s.set(hinge=0.8)
        blob = s.serialize()
    with SlaveSession(fmu) as s2:
        s2.deserialize(blob, 0.0)
        assert s2.get("hinge") == 0.8
        s2.fmu.setupExperiment(startTime=0.0)
        s2.fmu.enterInitializationMode()
        s2.fmu.exitInitializationMode()
        assert s2.step(0.015, alpha=0.01)


def test_variable_communication_steps(fmu):
    """Steps of any length: the solver sub-steps; the result equals the Python API's."""
    steps = [0.015, 0.03, 0.007, 0.1, 0.015, 0.2]
    times = np.concatenate([[0.0], np.cumsum(steps)])
    motion = harmonic_motion(times)
    with SlaveSession(fmu, parameters=PARAMS) as s:
        s.initialise(**{n: float(v[0]) for n, v in motion.items()})
        got = []
        for k in range(len(steps)):
            assert s.step(times[k + 1] - times[k], **{n: float(v[k + 1]) for n, v in motion.items()})
            got.append(s.get(*OUTPUTS))
        assert s.get("solver_steps") == sum(max(1, int(np.ceil(h / 0.015 * (1 - 1e-12)))) for h in steps)
    want = reference_run(CONFIG, times, motion)
    np.testing.assert_allclose(np.array(got, dtype=float), np.array(want, dtype=float), rtol=0, atol=1e-12)


def test_start_time_offset(fmu):
    """The experiment may start at t0 != 0; the solver's clock starts at 0 there."""
    times = communication_times(5.0, 0.03, 10)
    motion = harmonic_motion(times - 5.0)
    result = _simulate(fmu, times, end_of_step_inputs(times, **motion))
    want = np.array(reference_run(CONFIG, times - 5.0, motion), dtype=float)
    np.testing.assert_allclose(_rows(result)[1:], want, rtol=0, atol=1e-12)


def test_dimensional_loads(fmu):
    params = {"chord": 0.3, "u_ref": 12.0, "rho": 1.2, "dt": 0.015 * 0.3 / 12.0}
    with SlaveSession(fmu, parameters=params) as s:
        s.initialise()
        for _ in range(5):
            assert s.step(params["dt"], alpha=0.05)
        cl, lift, cm, moment = s.get("Cl", "lift", "Cm", "moment")
    q = 0.5 * 1.2 * 12.0**2
    assert lift == pytest.approx(cl * q * 0.3, rel=1e-12)
    assert moment == pytest.approx(cm * q * 0.3**2, rel=1e-12)


def test_recording_parameter_writes_mcap(fmu, tmp_path):
    import mcap  # noqa: F401
    from ldvm_cosim.recording import read_recording

    path = tmp_path / "run.mcap"
    with SlaveSession(fmu, parameters={"record_path": str(path), "snapshot_every": 5}) as s:
        s.initialise()
        cls = []
        for k in range(12):
            assert s.step(0.015, alpha=0.01 * (k + 1))
            cls.append(s.get("Cl"))
    run = read_recording(path)
    assert len(run.steps.cl) == 12
    np.testing.assert_array_equal(np.asarray(run.steps.cl), np.asarray(cls))


def test_reset_gives_a_fresh_instance(fmu):
    def run(s):
        s.initialise()
        return [(s.step(0.015, alpha=0.01 * k), s.get("Cl"))[1] for k in range(6)]

    with SlaveSession(fmu, parameters={"hinge": 0.75}) as s:
        first = run(s)
        s.fmu.reset()  # pythonfmu re-creates the Python object: parameters back to their start values
        assert s.get("hinge") == 1.0 and s.get("Cl") == 0.0
        s.set(hinge=0.75)
        s.time = 0.0
        assert run(s) == first
