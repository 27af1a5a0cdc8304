"""The flexible-plate FMU (LdvmPlate.fmu): build and validation, name-to-name interface with the
aerofoil FMU's modal variables, steps bitwise equal to the Python FlexiblePlate, FMU state, failures;
the SSP systems aero_plate.ssd (aerofoil + plate) and aero_section_plate.ssd (aerofoil + section +
plate) under libcosimpy against the same Jacobi schemes in Python."""

import math
import zipfile

import numpy as np
import pytest

import pythonfmu  # noqa: F401  (a test dependency: fail, never skip, when missing)
import fmpy

from ldvm_cosim.fmu.aero import variables as av
from ldvm_cosim.fmu.drive import SlaveSession
from ldvm_cosim.fmu.plate import variables as pv
from ldvm_cosim.fmu.plate.adapter import rigid_vector
from ldvm_cosim.fmu.plate.parameters import flexible_plate
from ldvm_cosim.fmu.section import variables as sv
from ldvm_cosim.fmu.testing import built_fmu

PLATE = {"n_modes": 3, "mode_1": "beam 1 clamped_le", "mode_2": "beam 2 clamped_le", "mode_3": "chebyshev 2",
         "mass": 2.5, "stiffness": 0.8, "damping_1": 0.02, "damping_2": 0.05, "chord": 0.5, "u_ref": 3.0,
         "rho": 1.2, "pivot": 0.3, "hinge": 0.75, "q0_1": 0.01, "q_dot0_2": -0.02}
DT = 0.02
OUT = [f"q_{j}" for j in (1, 2, 3)] + [f"q_dot_{j}" for j in (1, 2, 3)] + ["energy"]


def full(given):
    values = {v.name: v.start for v in pv.VARIABLES if v.causality == "parameter"}
    values.update(given)
    return values


def inputs_at(k):
    t = k * DT
    return {"q_force_1": 0.3 * math.sin(1.3 * t), "q_force_2": -0.1 * math.cos(0.7 * t), "q_force_3": 0.05,
            "h_ddot": 0.4 * math.sin(2.0 * t), "alpha_ddot": 0.2 * math.cos(1.1 * t), "beta_ddot": 0.1 * math.sin(t)}


@pytest.fixture(scope="module")
def fmu(fmu_folder):
    return built_fmu(fmu_folder, model="plate")


@pytest.fixture(scope="module")
def unzipped(fmu, tmp_path_factory):
    folder = tmp_path_factory.mktemp("plate_unzipped")
    with zipfile.ZipFile(fmu) as z:
        z.extractall(folder)
    return folder, fmpy.read_model_description(str(folder))


def session(unzipped, **kw):
    folder, md = unzipped
    return SlaveSession(None, unzip_dir=folder, model_description=md, instance_name="plate", **kw)


def test_plate_fmu_validates_and_is_name_compatible_with_the_aerofoil(fmu):
    from fmpy.validation import validate_fmu as fmpy_validate
    from ldvm_cosim.fmu.validate import validate_fmu

    assert fmpy_validate(str(fmu)) == []
    assert validate_fmu(fmu) == []
    md = fmpy.read_model_description(str(fmu))
    assert md.coSimulation.modelIdentifier == "LdvmPlate"
    by_name = {v.name: v for v in md.modelVariables}
    for j in range(1, pv.MAX_MODES + 1):
        for name, causality in ((f"q_force_{j}", "input"), (f"q_{j}", "output"), (f"q_dot_{j}", "output")):
            assert by_name[name].causality == causality and by_name[name].unit == av.BY_NAME[name].unit, name
            assert av.BY_NAME[name].causality != causality
    assert [v.name for v in md.modelVariables] == [v.name for v in pv.VARIABLES]
    assert by_name["stiffness"].unit == "N.m" and by_name["mass"].unit == "kg/m2"


def reference(hold, n):
    ref = flexible_plate(full(PLATE))
    rows = []
    for k in range(1, n + 1):
        u = inputs_at(k)
        f = np.array([u[f"q_force_{j}"] for j in (1, 2, 3)]) * ref.load_scale
        r = rigid_vector(u["h_ddot"], u["alpha_ddot"], u["beta_ddot"])
        if hold:
            ref.set_loads(f)
            ref.set_rigid(r)
        ref.step(f, DT, rigid=r)
        rows.append(list(ref.displacement) + list(ref.velocity) + [ref.energy()])
    return np.array(rows), ref


@pytest.mark.parametrize("hold", [True, False])
def test_steps_match_the_python_plate_bitwise(unzipped, hold):
    n = 80
    want, ref = reference(hold, n)
    with session(unzipped, parameters=dict(PLATE, hold_loads=hold)) as s:
        s.initialise(0.0)
        assert s.get("q_1", "q_dot_2", "q_4") == [0.01, -0.02, 0.0]
        got = []
        for k in range(1, n + 1):
            assert s.step(DT, **inputs_at(k))
            got.append(list(s.get(*OUT)))
        assert s.get("plate_steps") == n and s.get("last_error") == "" and s.get("q_4", "q_dot_4") == [0.0, 0.0]
    np.testing.assert_array_equal(np.array(got), want)
    assert abs(ref.energy_balance()["work_inertial"]) > 0


def test_fmu_state_rollback_and_serialisation(unzipped):
    with session(unzipped, parameters=PLATE) as s:
        s.initialise(0.0)
        for k in range(1, 6):
            s.step(DT, **inputs_at(k))
        saved = s.get_state()
        blob = s.serialize()
        assert blob[:8] == b"LDVMPLT1"
        first = [s.step(DT, q_force_1=0.2) and s.get(*OUT) for _ in range(3)]
        s.set_state(saved)
        again = [s.step(DT, q_force_1=0.2) and s.get(*OUT) for _ in range(3)]
        s.free_state(saved)
    assert first == again
    with session(unzipped, parameters={"mass": 9.0}) as s2:   # other parameters: rebuilt from the state
        s2.initialise(0.0)
        s2.deserialize(blob, 5 * DT)
        other = [s2.step(DT, q_force_1=0.2) and s2.get(*OUT) for _ in range(3)]
    assert other == first


def test_bad_inputs_and_parameters_are_refused_by_name(unzipped):
    with session(unzipped, parameters=PLATE) as s:
        s.initialise(0.0)
        assert s.step(DT, q_force_1=0.1)
        before = s.get(*OUT)
        assert not s.step(DT, q_force_2=float("nan"))
        message = s.get("last_error")
        assert "not finite" in message and "q_force_2=nan" in message and "unchanged" in message
        assert s.get(*OUT) == before
        assert s.step(DT, q_force_2=0.0) and s.get("last_error") == ""
    for bad, needle in (({"stiffness": -1.0}, "parameter stiffness = -1.0"), ({"n_modes": 5}, "n_modes = 5"),
                        ({"n_modes": 2, "mode_2": "beam 1 pinned"}, "mode_2"),
                        ({"damping_2": -0.5}, "parameter damping_2 = -0.5")):
        with session(unzipped, parameters=dict(PLATE, **bad)) as s:
            s.initialise(0.0)
            assert not s.step(DT)
            assert needle in s.get("last_error"), s.get("last_error")


def test_variables_md_documents_the_plate():
    from ldvm_cosim.fmu.docs import PLATE_BEGIN, variables_md_is_current, variables_md_path

    text = variables_md_path().read_text(encoding="utf-8")
    assert PLATE_BEGIN in text and "| `q_force_1` |" in text
    assert variables_md_is_current(), "run: ldvm-cosim fmu variables --write"


def test_aero_plate_ssd_connects_name_to_name_and_its_parameters_build():
    import xml.etree.ElementTree as ET

    from ldvm_cosim.fmu.aero.parameters import solver_config
    from ldvm_cosim.fmu.build import interface_dir
    from ldvm_cosim.fmu.ssp import NAMESPACES, component_parameters, fixed_step_experiment

    ssd = interface_dir() / "systems" / "aero_plate.ssd"
    params = component_parameters(ssd)
    tables = {"aero": av.BY_NAME, "plate": pv.BY_NAME}
    root = ET.parse(ssd).getroot()
    connections = root.findall(".//ssd:Connection", NAMESPACES)
    assert len(connections) == 6
    for c in connections:
        start, end = tables[c.get("startElement")][c.get("startConnector")], tables[c.get("endElement")][c.get("endConnector")]
        assert (start.causality, end.causality) == ("output", "input") and start.unit == end.unit
    aero_defaults = {v.name: v.start for v in av.VARIABLES if v.causality == "parameter"}
    cfg = solver_config({**aero_defaults, **params["aero"]})
    plate = flexible_plate(full(params["plate"]))
    assert cfg.modes == plate.modes and (cfg.chord, cfg.u_ref, cfg.rho, cfg.pivot) == (
        plate.chord, plate.u_ref, plate.rho, plate.pivot)
    assert plate.natural_frequencies()[0] == pytest.approx(1.2546, abs=1e-4)
    assert fixed_step_experiment(ssd) == (0.0, 15.0, 0.05)


@pytest.mark.slow  # builds and precompiles the aerofoil's FMU as well
def test_libcosimpy_runs_the_aero_plate_ssd_as_the_python_jacobi_pair(fmu, fmu_folder, tmp_path):
    """interface/systems/aero_plate.ssd under libcosimpy (next to build/LdvmAero.fmu and
    build/LdvmPlate.fmu): the plate released from q_1 = 0.02 in still air, the aerofoil's generalised
    forces and the plate's deflections exchanged every 0.05 — the parallel (Jacobi) explicit scheme,
    step for step the Python pair's."""
    import shutil

    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
    from libcosimpy.CosimObserver import CosimObserver

    from ldvm_cosim.aero.solver import AeroSolver
    from ldvm_cosim.coupling import ExplicitStaggered
    from ldvm_cosim.fmu.aero.parameters import solver_config
    from ldvm_cosim.fmu.build import interface_dir
    from ldvm_cosim.fmu.ssp import component_parameters

    ssd = interface_dir() / "systems" / "aero_plate.ssd"
    (tmp_path / "systems").mkdir()
    (tmp_path / "build").mkdir()
    shutil.copy(ssd, tmp_path / "systems")
    shutil.copy(fmu, tmp_path / "build" / "LdvmPlate.fmu")
    shutil.copy(built_fmu(fmu_folder, model="aero"), tmp_path / "build" / "LdvmAero.fmu")
    log_output_level(CosimLogLevel.WARNING)
    execution = CosimExecution.from_ssp_file(str(tmp_path / "systems" / ssd.name))
    plate_i = execution.slave_index_from_instance_name("plate")
    aero_i = execution.slave_index_from_instance_name("aero")
    observer = CosimObserver.create_last_value()
    execution.add_observer(observer)
    n = 60
    rows = []
    for _ in range(n):
        assert execution.step()
        rows.append(observer.last_real_values(plate_i, [pv.vr_of("q_1"), pv.vr_of("q_2")])
                    + observer.last_real_values(aero_i, [av.vr_of("q_force_1")]))
    got = np.array(rows)

    params = component_parameters(ssd)
    aero_defaults = {v.name: v.start for v in av.VARIABLES if v.causality == "parameter"}
    pair = (AeroSolver(solver_config({**aero_defaults, **params["aero"]})), flexible_plate(full(params["plate"])))
    want = ExplicitStaggered(*pair, scheme="jacobi").run(n, 0.05)
    assert np.all(np.isfinite(got)) and abs(got[0, 0] - 0.02) < 0.005    # released from q_1 = 0.02
    assert np.max(np.abs(got[:, 0] - np.asarray(want["q_1"]))) < 1e-10
    assert np.max(np.abs(got[:, 2] - np.asarray(want["q_force_1"]))) < 1e-10
    assert np.ptp(got[:, 0]) > 0.01                                      # it vibrates


# -- aero_section_plate.ssd: the aerofoil, the section and the plate ------------------------------

def three_components(params):
    """The aerofoil, the section and the plate of the system file's parameters, as the FMUs build them."""
    from ldvm_cosim.aero.solver import AeroSolver
    from ldvm_cosim.fmu.aero.parameters import solver_config
    from ldvm_cosim.fmu.section.parameters import typical_section

    def with_defaults(table, given):
        return {**{v.name: v.start for v in table if v.causality == "parameter"}, **given}

    return (AeroSolver(solver_config(with_defaults(av.VARIABLES, params["aero"]))),
            typical_section(with_defaults(sv.VARIABLES, params["section"])),
            flexible_plate(with_defaults(pv.VARIABLES, params["plate"])))


def jacobi_three(params, n, dt, accelerations=True):
    """The three-FMU system's scheme in Python: libcosim's fixed-step (Jacobi) algorithm over the
    objects the FMUs wrap, each stepped as its FMU's adapter steps it (hold_loads = true).

    Every step starts from the values the components output at t: the aerofoil steps to the section's
    and the plate's motion at t; the section holds the aerofoil's loads at t (set_loads, then step);
    the plate holds the aerofoil's q_force at t and the section's accelerations at t (those after the
    section's previous step, under the loads it held then). The aerofoil's outputs before its first
    step are 0; the section's accelerations then are those of its initial state under no force (what
    its FMU shows during initialisation). ``accelerations=False`` leaves the plate's rigid inputs at 0.
    Returns the rows [alpha, h, alpha_ddot, q_1, q_2, lift, q_force_1] after each step.
    """
    aero, section, plate = three_components(params)
    aero.reset(section.body_state().replace(q=tuple(plate.displacement), q_dot=tuple(plate.velocity)))
    rigid_loads, cq = np.zeros(section.ndof), np.zeros(plate.n_modes)
    rows = []
    for _ in range(n):
        body = section.body_state().replace(q=tuple(float(x) for x in plate.displacement),
                                            q_dot=tuple(float(x) for x in plate.velocity))
        accel = np.concatenate([section.acceleration, np.zeros(3 - section.ndof)]) if accelerations else np.zeros(3)
        loads = aero.step(body, dt)
        section.set_loads(rigid_loads)
        section.step(rigid_loads, dt)
        forces, rigid = cq * plate.load_scale, rigid_vector(*accel)
        plate.set_loads(forces)
        plate.set_rigid(rigid)
        plate.step(forces, dt, rigid=rigid)
        rigid_loads = np.array([loads.lift, loads.moment, loads.hinge_moment][: section.ndof])
        cq = np.array(loads.q_force[: plate.n_modes], dtype=float)
        rows.append([section.displacement[1], section.displacement[0], section.acceleration[1],
                     *plate.displacement[:2], loads.lift, loads.q_force[0]])
    return np.array(rows)


def test_aero_section_plate_ssd_connects_name_to_name_and_its_parameters_build():
    import math
    import xml.etree.ElementTree as ET

    from ldvm_cosim.fmu.build import interface_dir
    from ldvm_cosim.fmu.ssp import NAMESPACES, component_parameters, fixed_step_experiment

    ssd = interface_dir() / "systems" / "aero_section_plate.ssd"
    params = component_parameters(ssd)
    tables = {"aero": av.BY_NAME, "section": sv.BY_NAME, "plate": pv.BY_NAME}
    root = ET.parse(ssd).getroot()
    declared = {(comp.get("name"), c.get("name")): c.get("kind")
                for comp in root.findall(".//ssd:Component", NAMESPACES)
                for c in comp.findall("ssd:Connectors/ssd:Connector", NAMESPACES)}
    connections = root.findall(".//ssd:Connection", NAMESPACES)
    pairs = set()
    for c in connections:
        a, b = (c.get("startElement"), c.get("startConnector")), (c.get("endElement"), c.get("endConnector"))
        assert a[1] == b[1], (a, b)                                   # name to name
        start, end = tables[a[0]][a[1]], tables[b[0]][b[1]]
        assert (start.causality, end.causality) == ("output", "input") and start.unit == end.unit, (a, b)
        assert (declared[a], declared[b]) == ("output", "input")
        pairs.add((a[0], b[0], a[1]))
    assert len(connections) == len(pairs) == 18 and set(declared) == {x for c in connections for x in (
        (c.get("startElement"), c.get("startConnector")), (c.get("endElement"), c.get("endConnector")))}
    modal = {f"q_{j}" for j in (1, 2)} | {f"q_dot_{j}" for j in (1, 2)}
    assert {n for s, e, n in pairs if (s, e) == ("section", "aero")} == set(sv.MOTION_NAMES)
    assert {n for s, e, n in pairs if (s, e) == ("aero", "section")} == set(sv.INPUT_NAMES)
    assert {n for s, e, n in pairs if (s, e) == ("plate", "aero")} == modal
    assert {n for s, e, n in pairs if (s, e) == ("aero", "plate")} == {"q_force_1", "q_force_2"}
    assert {n for s, e, n in pairs if (s, e) == ("section", "plate")} == set(pv.RIGID_INPUTS)

    aero, section, plate = three_components(params)
    cfg = aero.config
    assert cfg.modes == plate.modes and plate.n_modes == 2
    assert (cfg.chord, cfg.u_ref, cfg.rho, cfg.pivot) == (plate.chord, plate.u_ref, plate.rho, plate.pivot)
    assert (section.chord, section.u_ref, section.rho) == (cfg.chord, cfg.u_ref, cfg.rho)
    assert cfg.pivot == pytest.approx((1 + params["section"]["a"]) / 2, abs=1e-12) and section.ndof == 2
    assert params["aero"]["hinge"] == params["plate"]["hinge"] == 1.0
    assert params["section"]["alpha0"] == pytest.approx(math.radians(2.0)) and plate.displacement.tolist() == [0, 0]
    assert params["section"]["hold_loads"] and params["plate"]["hold_loads"]
    assert plate.natural_frequencies()[0] == pytest.approx(2.8054, abs=1e-4)
    assert np.all(section.acceleration != 0.0)                       # released: the modes feel it from step 1
    assert fixed_step_experiment(ssd) == (0.0, 15.0, 0.05) and params["aero"]["dt"] == 0.05


@pytest.mark.slow  # builds and precompiles the aerofoil's FMU as well
def test_libcosimpy_runs_the_aero_section_plate_ssd_as_the_python_jacobi_scheme(fmu, fmu_folder, tmp_path):
    """interface/systems/aero_section_plate.ssd under libcosimpy (next to build/LdvmAero.fmu,
    build/LdvmSection.fmu and build/LdvmPlate.fmu), 300 steps, against :func:`jacobi_three`. libcosim's
    clock is integer nanoseconds: the FMUs' step is 0.05 to a few ulps, hence a bound, not bitwise."""
    import shutil

    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
    from libcosimpy.CosimObserver import CosimObserver

    from ldvm_cosim.fmu.build import interface_dir
    from ldvm_cosim.fmu.ssp import component_parameters, fixed_step_experiment

    ssd = interface_dir() / "systems" / "aero_section_plate.ssd"
    (tmp_path / "systems").mkdir()
    (tmp_path / "build").mkdir()
    shutil.copy(ssd, tmp_path / "systems")
    shutil.copy(fmu, tmp_path / "build" / "LdvmPlate.fmu")
    for model, name in (("aero", "LdvmAero.fmu"), ("section", "LdvmSection.fmu")):
        shutil.copy(built_fmu(fmu_folder, model=model), tmp_path / "build" / name)
    log_output_level(CosimLogLevel.WARNING)
    execution = CosimExecution.from_ssp_file(str(tmp_path / "systems" / ssd.name))
    assert execution.num_slaves() == 3
    index = {name: execution.slave_index_from_instance_name(name) for name in ("aero", "section", "plate")}
    observer = CosimObserver.create_last_value()
    execution.add_observer(observer)
    _, stop, step = fixed_step_experiment(ssd)
    n = int(round(stop / step))
    rows = []
    for _ in range(n):
        assert execution.step()
        rows.append(observer.last_real_values(index["section"], [sv.vr_of(v) for v in ("alpha", "h", "alpha_ddot")])
                    + observer.last_real_values(index["plate"], [pv.vr_of("q_1"), pv.vr_of("q_2")])
                    + observer.last_real_values(index["aero"], [av.vr_of("lift"), av.vr_of("q_force_1")]))
    got = np.array(rows)

    params = component_parameters(ssd)
    want = jacobi_three(params, n, step)
    assert np.all(np.isfinite(got)) and n == 300
    diff = np.max(np.abs(got - want), axis=0)
    assert np.all(diff < 1e-10), dict(zip(("alpha", "h", "alpha_ddot", "q_1", "q_2", "lift", "q_force_1"), diff))
    # the accelerations reached the plate: without them its response is another one
    assert np.max(np.abs(got[:, 3] - jacobi_three(params, n, step, accelerations=False)[:, 3])) > 1e-3
    # the documented behaviour: released from alpha0, the pitch decays; the plate vibrates
    alpha0 = params["section"]["alpha0"]
    assert np.max(np.abs(got[: n // 4, 0])) > 0.9 * alpha0 and np.max(np.abs(got[-n // 4:, 0])) < 0.1 * alpha0
    assert np.ptp(got[:, 3]) > 0.01
