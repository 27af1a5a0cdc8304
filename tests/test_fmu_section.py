"""The typical-section FMU (LdvmSection.fmu): build, validation, name-to-name interface with the
aerofoil FMU, step semantics against the Python TypicalSection, FMU state, failures, the CLI."""

import argparse
import math
import zipfile
import xml.etree.ElementTree as ET

import numpy as np
import pytest

import pythonfmu  # noqa: F401  (a test dependency: fail, never skip, when missing)
import fmpy  # noqa: F401

from ldvm_cosim.fmu.section import variables as sv  # noqa: E402
from ldvm_cosim.fmu.aero import variables as av  # noqa: E402
from ldvm_cosim.fmu.plate import variables as pv  # noqa: E402
from ldvm_cosim.fmu.drive import SlaveSession  # noqa: E402
from ldvm_cosim.fmu.section.adapter import SectionAdapter  # noqa: E402
from ldvm_cosim.fmu.section.parameters import typical_section  # noqa: E402
from ldvm_cosim.fmu.testing import built_fmu  # noqa: E402

# a 3-DOF NACA-685-type section with nonlinear springs (all code paths: flap, cubic, freeplay)
FLAP = {"mu": 4.0, "a": -0.4, "x_alpha": 0.2, "r_alpha2": 0.25, "omega_h": 0.25, "has_flap": True, "c": 0.6,
        "x_beta": 0.0, "r_beta2": 0.0012, "omega_beta": 0.25 * math.sqrt(1.5), "zeta_alpha": 0.02,
        "speed_index": 0.8, "chord": 0.5, "u_ref": 3.0, "rho": 1.2, "cubic_alpha": 3.0, "freeplay_beta": 0.002,
        "alpha0": 0.03, "h0": -0.01, "beta0": 0.01}
DT = 0.02


def full(given):
    values = {v.name: v.start for v in sv.VARIABLES if v.causality == "parameter"}
    values.update(given)
    return values


def loads_at(k):
    """A made-up load history [lift, moment, hinge moment] (N/m, N·m/m) at step k."""
    t = k * DT
    return [2.0 * math.sin(1.3 * t) + 0.5, 0.3 * math.cos(0.7 * t), 0.01 * math.sin(2.1 * t)]


@pytest.fixture(scope="module")
def fmu(fmu_folder):
    return built_fmu(fmu_folder, model="section")


@pytest.fixture(scope="module")
def unzipped(fmu, tmp_path_factory):
    folder = tmp_path_factory.mktemp("section_unzipped")
    with zipfile.ZipFile(fmu) as z:
        z.extractall(folder)
    return folder, fmpy.read_model_description(str(folder))


def session(unzipped, **kw):
    folder, md = unzipped
    return SlaveSession(None, unzip_dir=folder, model_description=md, instance_name="section", **kw)


def test_section_fmu_validates_and_is_name_compatible_with_the_aerofoil(fmu):
    from fmpy.validation import validate_fmu as fmpy_validate
    from ldvm_cosim.fmu.validate import validate_fmu

    assert fmpy_validate(str(fmu)) == []
    assert validate_fmu(fmu) == []
    md = fmpy.read_model_description(str(fmu))
    assert md.coSimulation.modelIdentifier == "LdvmSection"
    assert md.coSimulation.canGetAndSetFMUstate and md.coSimulation.canSerializeFMUstate
    by_name = {v.name: v for v in md.modelVariables}
    # the section's outputs are the aerofoil's inputs, its inputs the aerofoil's load outputs: same
    # names, units and Real type, opposite causality
    for name in av.BODY_INPUT_NAMES:  # (the aerofoil's gust_velocity comes from the atmosphere)
        assert (by_name[name].causality, by_name[name].unit) == ("output", av.BY_NAME[name].unit), name
    for name in ("lift", "moment", "hinge_moment"):
        assert (by_name[name].causality, by_name[name].unit) == ("input", av.BY_NAME[name].unit), name
    # its accelerations are the plate's rigid-acceleration inputs
    for name in pv.RIGID_INPUTS:
        assert (by_name[name].causality, by_name[name].unit) == ("output", pv.BY_NAME[name].unit), name
        assert pv.BY_NAME[name].causality == "input"
    assert [v.name for v in md.modelVariables] == [v.name for v in sv.VARIABLES]
    initial = {u.variable.name: [d.name for d in (u.dependencies or [])] for u in md.initialUnknowns}
    assert initial["alpha"] == ["alpha0"] and initial["beta_dot"] == ["beta_dot0"]
    assert "mu" in initial["energy"] and initial["section_steps"] == []
    assert initial["alpha_ddot"] == initial["energy"]
    with zipfile.ZipFile(fmu) as z:
        names = set(z.namelist())
        slave = z.read("resources/ldvm_cosim_section_slave.py").decode()
    assert "resources/ldvm_cosim_section_impl.py" in names and "resources/ldvm_cosim/__init__.py" in names
    assert "\nclass " not in slave  # the entry module (executed per instance) defines no class


def test_outputs_show_the_initial_state_during_initialisation(unzipped):
    with session(unzipped, parameters={k: v for k, v in FLAP.items()}) as s:
        s.fmu.setupExperiment(startTime=0.0)
        s.fmu.enterInitializationMode()
        got = s.get("alpha", "h", "beta", "alpha_dot", "energy", *sv.ACCELERATION_NAMES)
        s.fmu.exitInitializationMode()
    want = typical_section(full(FLAP))
    assert got[:4] == [FLAP["alpha0"], FLAP["h0"], FLAP["beta0"], 0.0]
    assert got[4] == pytest.approx(want.energy(), rel=1e-14) and got[4] > 0
    assert got[5:] == list(want.acceleration) and min(abs(a) for a in got[5:]) > 0   # no force: the springs'


@pytest.mark.parametrize("hold", [True, False])
def test_steps_match_the_python_section_exactly(unzipped, hold):
    """hold_loads = true: set_loads(Q) then step(Q) (the explicit master's step with the 'last'
    predictor); false: step(Q) only. The FMU passes doubles through unchanged, so: bitwise (the
    accelerations are TypicalSection.acceleration after the step, under the end-of-step loads)."""
    n = 60
    ref = typical_section(full(FLAP))
    want = []
    for k in range(1, n + 1):
        if hold:
            ref.set_loads(loads_at(k))
        body = ref.step(loads_at(k), DT)
        want.append([getattr(body, m) for m in sv.MOTION_NAMES] + [ref.energy()] + list(ref.acceleration))
    with session(unzipped, parameters=dict(FLAP, hold_loads=hold)) as s:
        s.initialise(0.0)
        got = []
        for k in range(1, n + 1):
            lift, moment, hinge = loads_at(k)
            assert s.step(DT, lift=lift, moment=moment, hinge_moment=hinge)
            got.append(list(s.get(*sv.MOTION_NAMES, "energy", *sv.ACCELERATION_NAMES)))
        assert s.get("section_steps") == n and s.get("last_error") == ""
    np.testing.assert_array_equal(np.array(got), np.array(want))
    assert np.max(np.abs(np.array(got)[:, 4])) > 1e-3          # the flap moves


def test_hold_and_end_of_step_loads_differ(unzipped):
    out = {}
    for hold in (True, False):
        with session(unzipped, parameters=dict(FLAP, hold_loads=hold)) as s:
            s.initialise(0.0)
            for k in range(1, 11):
                lift, moment, hinge = loads_at(k)
                s.step(DT, lift=lift, moment=moment, hinge_moment=hinge)
            out[hold] = s.get("alpha")
    assert abs(out[True] - out[False]) > 1e-9


def test_fmu_state_rollback_and_serialisation(unzipped):
    with session(unzipped, parameters=FLAP) as s:
        s.initialise(0.0)
        for k in range(1, 6):
            s.step(DT, lift=loads_at(k)[0], moment=loads_at(k)[1], hinge_moment=loads_at(k)[2])
        saved = s.get_state()
        blob = s.serialize()
        assert blob[:8] == b"LDVMSEC1"
        first = [s.step(DT, lift=1.0, moment=0.1, hinge_moment=0.0) and s.get(*sv.MOTION_NAMES) for _ in range(3)]
        s.set_state(saved)
        again = [s.step(DT, lift=1.0, moment=0.1, hinge_moment=0.0) and s.get(*sv.MOTION_NAMES) for _ in range(3)]
        s.free_state(saved)
    assert first == again
    # a fresh instance with other parameters continues from the serialized state identically
    with session(unzipped, parameters={"mu": 50.0}) as s2:
        s2.initialise(0.0)
        s2.deserialize(blob, 5 * DT)
        other = [s2.step(DT, lift=1.0, moment=0.1, hinge_moment=0.0) and s2.get(*sv.MOTION_NAMES) for _ in range(3)]
    assert other == first


def test_many_instances_in_one_process(unzipped):
    """pythonfmu 0.7.0 re-executes the entry module per instance and releases its namespace once too
    often: without the held namespace, instantiation fails after a few instances."""
    import sys

    for k in range(30):
        with session(unzipped, parameters={"alpha0": 0.001 * k}) as s:
            s.initialise(0.0)
            assert s.step(DT)
            assert (s.get("alpha") != 0.0) == (k > 0)
    assert "ldvm_cosim_section_impl" in sys.modules and "ldvm_cosim_section_slave" in sys.modules
    assert sys.path.count(str(unzipped[0] / "resources")) <= 1


def test_a_bad_load_is_refused_and_the_instance_stays_usable(unzipped):
    with session(unzipped, parameters=FLAP) as s:
        s.initialise(0.0)
        assert s.step(DT, lift=1.0, moment=0.0, hinge_moment=0.0)
        before = s.get(*sv.MOTION_NAMES)
        assert not s.step(DT, lift=float("nan"))
        message = s.get("last_error")
        assert "not finite" in message and "lift=nan" in message and "unchanged" in message
        assert s.get(*sv.MOTION_NAMES) == before and s.time == pytest.approx(DT)
        assert s.step(DT, lift=1.0)                                 # retry from where it was
        assert s.get("last_error") == "" and s.get("section_steps") == 2


def test_a_bad_parameter_fails_every_step_with_its_name(unzipped):
    with session(unzipped, parameters={"mu": -1.0}) as s:
        s.initialise(0.0)
        assert not s.step(DT)
        assert "parameter mu = -1.0" in s.get("last_error")
    with session(unzipped, parameters={"beta0": 0.1}) as s:       # no flap, but a flap angle
        s.initialise(0.0)
        assert not s.step(DT)
        assert "beta0" in s.get("last_error") and "has_flap" in s.get("last_error")


def test_adapter_refuses_parameters_after_initialisation():
    messages = []
    adapter = SectionAdapter(lambda status, text: messages.append((status, text)))
    adapter.set("Real", [sv.vr_of("alpha0")], [0.2])
    assert adapter.get("Real", [sv.vr_of("alpha")]) == [0.2]       # the initial state, before initialisation
    assert adapter.exit_initialisation()
    adapter.set("Real", [sv.vr_of("mu")], [1.0])
    assert messages and "fixed after initialisation" in messages[-1][1]
    assert adapter.parameters()["mu"] == 100.0
    assert math.isnan(adapter.get("Real", [sv.vr_of("section_steps")])[0])         # wrong type: neutral value
    assert adapter.do_step(0.0, 0.05) and not adapter.do_step(0.0, 0.05)            # not where it is


def test_adapter_accelerations_of_a_two_dof_section():
    """Without a flap beta_ddot is 0; h_ddot, alpha_ddot are the section's own acceleration, also
    before initialisation (the initial state under no force) and 0 for parameters that build none."""
    adapter = SectionAdapter()
    vrs = [sv.vr_of(n) for n in sv.ACCELERATION_NAMES]
    adapter.set("Real", [sv.vr_of("alpha0"), sv.vr_of("h0")], [0.05, 0.01])
    ref = typical_section(full({"alpha0": 0.05, "h0": 0.01}))
    assert adapter.get("Real", vrs) == list(ref.acceleration) + [0.0]
    assert adapter.exit_initialisation()
    adapter.set("Real", [sv.vr_of("lift"), sv.vr_of("moment")], [0.3, -0.02])
    assert adapter.do_step(0.0, 0.05)
    ref.set_loads([0.3, -0.02])
    ref.step([0.3, -0.02], 0.05)
    got = adapter.get("Real", vrs)
    assert got == list(ref.acceleration) + [0.0] and got[1] != 0.0
    bad = SectionAdapter()
    bad.set("Real", [sv.vr_of("mu"), sv.vr_of("alpha0")], [-1.0, 0.05])
    assert bad.get("Real", vrs + [sv.vr_of("alpha")]) == [0.0, 0.0, 0.0, 0.05]


def test_cli_builds_the_section_fmu_and_keeps_the_default(tmp_path, monkeypatch):
    from ldvm_cosim.commands import fmu as fmu_cmd
    from ldvm_cosim.fmu import build as build_module

    parser = argparse.ArgumentParser(prog="ldvm-cosim")
    fmu_cmd.register(parser.add_subparsers(dest="command"))
    args = parser.parse_args(["fmu", "build"])
    assert args.model == "aero"                                     # the default is unchanged
    out = tmp_path / "both"
    args = parser.parse_args(["fmu", "build", "--model", "all", "-o", str(out), "--no-precompile"])
    assert args.func(args) == 0
    assert (out / "LdvmAero.fmu").is_file() and (out / "LdvmSection.fmu").is_file()
    md = ET.fromstring(zipfile.ZipFile(out / "LdvmSection.fmu").read("modelDescription.xml"))
    assert md.get("modelName") == "LdvmSection"
    assert build_module.default_fmu_path("section").name == "LdvmSection.fmu"
    assert build_module.DEFAULT_FMU_PATH.name == "LdvmAero.fmu"


def test_variables_md_documents_the_section():
    from ldvm_cosim.fmu.docs import SECTION_BEGIN, variables_md_is_current, variables_md_path

    text = variables_md_path().read_text(encoding="utf-8")
    assert SECTION_BEGIN in text and "| `hold_loads` |" in text
    assert variables_md_is_current(), "run: ldvm-cosim fmu variables --write"
