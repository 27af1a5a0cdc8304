"""Optional FMI 3.0 variant (pythonfmu3): builds, validates, matches the Python API, rolls back."""

import math

import numpy as np
import pytest

import pythonfmu3  # noqa: F401  (a test dependency: fail, never skip, when missing)
import fmpy as fmpy

from ldvm_cosim import SolverConfig  # noqa: E402
from ldvm_cosim.fmu.drive import communication_times, end_of_step_inputs  # noqa: E402
from ldvm_cosim.fmu.testing import harmonic_motion, reference_run  # noqa: E402
from ldvm_cosim.fmu.aero.variables import vr_of  # noqa: E402


@pytest.fixture(scope="module")
def fmu3(tmp_path_factory):
    from ldvm_cosim.fmu.build3 import build_fmu3

    return build_fmu3(tmp_path_factory.mktemp("fmu3") / "LdvmAero3.fmu")


def test_fmi3_validates(fmu3):
    from fmpy.validation import validate_fmu

    assert validate_fmu(str(fmu3)) == []
    md = fmpy.read_model_description(str(fmu3))
    assert md.fmiVersion == "3.0" and md.coSimulation is not None


def test_fmi3_simulation_matches_python_api(fmu3):
    times = communication_times(0.0, 0.03, 50)
    motion = harmonic_motion(times)
    r = fmpy.simulate_fmu(str(fmu3), stop_time=float(times[-1]), output_interval=0.03,
                          input=end_of_step_inputs(times, **motion), start_values={"hinge": 0.75},
                          output=["Cl", "Cm", "n_tev"])
    got = np.array([[float(r[n][k]) for n in ("Cl", "Cm", "n_tev")] for k in range(1, len(r))])
    want = np.array(reference_run(SolverConfig(hinge=0.75), times, motion, fields=("cl", "cm", "n_tev")), dtype=float)
    np.testing.assert_allclose(got, want, rtol=0, atol=1e-12)


def test_fmi3_state_rollback_and_failed_step(fmu3):
    from fmpy import extract, read_model_description
    from fmpy.fmi3 import FMU3Slave

    folder = extract(str(fmu3))
    md = read_model_description(folder)
    messages = []
    fmu = FMU3Slave(guid=md.guid, unzipDirectory=folder, modelIdentifier="LdvmAero3", instanceName="a3")
    fmu.instantiate(loggingOn=True, logMessage=lambda env, status, cat, msg: messages.append((status, msg.decode())))
    fmu.enterInitializationMode(startTime=0.0)
    fmu.exitInitializationMode()
    t = 0.0
    for k in range(10):
        fmu.setFloat64([vr_of("alpha")], [0.01 * k])
        fmu.doStep(t, 0.015)
        t += 0.015
    state = fmu.getFMUState()
    blob = fmu.serializeFMUState(state)
    fmu.setFloat64([vr_of("alpha")], [0.2])
    fmu.doStep(t, 0.015)
    first = fmu.getFloat64([vr_of("Cl"), vr_of("Cm")])
    fmu.setFMUState(state)
    fmu.setFloat64([vr_of("alpha")], [math.nan])
    with pytest.raises(Exception):
        fmu.doStep(t, 0.015)  # fmi3Discard
    assert "alpha = nan" in messages[-1][1]
    fmu.setFloat64([vr_of("alpha")], [0.2])
    fmu.doStep(t, 0.015)
    assert fmu.getFloat64([vr_of("Cl"), vr_of("Cm")]) == first
    restored = fmu.deserializeFMUState(blob)
    fmu.setFMUState(restored)  # the inputs are part of the state: set the new one again
    fmu.setFloat64([vr_of("alpha")], [0.2])
    fmu.doStep(t, 0.015)
    assert fmu.getFloat64([vr_of("Cl"), vr_of("Cm")]) == first
    fmu.freeFMUState(state)
    fmu.freeFMUState(restored)
    fmu.terminate()
    fmu.freeInstance()
