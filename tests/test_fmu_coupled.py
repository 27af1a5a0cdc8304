"""The aerofoil FMU and the section FMU coupled: the Python masters over fmpy-driven FMUs
(ldvm_cosim.coupling.fmu_components), and interface/systems/aeroelastic.ssd under libcosimpy.

The case is the SSP file's own (read from it): the NACA-685-type section without its flap at
U* = 1.0 (65 % of its flutter speed), α(0) = 2°, coarse chord, dt = 0.05 c/U.

Agreement expected, and why:

* fmpy pair vs Python pair, explicit master (serial or parallel): **bitwise**. The FMUs run the
  same code in the same process and FMI passes doubles unchanged; the section FMU with
  ``hold_loads`` does exactly the master's ``set_loads`` + ``step``.
* fmpy pair vs Python pair, implicit master (section FMU with ``hold_loads = false``): to the
  coupling's tolerance. The FMU's force at the start of a step is the last iterate the master gave,
  the Python section's the aerofoil's final answer; they differ by at most the loads residual
  (rtol = 1e-5 of the coefficients), which moves the motion by ~dt²/4·M⁻¹ΔQ per step: bound
  1e-6 rad on α (measured ≈ 1e-8).
* libcosim vs the Python explicit master with ``scheme="jacobi"``: to round-off. libcosim's
  fixed-step algorithm steps every FMU from t with the inputs set at t, then transfers the outputs
  (a Jacobi scheme; libcosim's fixed_step_algorithm.cpp, and the comparison below against the
  Gauss-Seidel master, which differs by ~1e-3 rad). Its clock is integer nanoseconds, so the step
  size the FMUs see is 0.05 to within a few ulps, not the Python master's 0.05: differences of
  ~1e-16 rad after 300 steps; bound 1e-12 rad (α) and 1e-10 (Cl).
"""

import math
import shutil

import numpy as np
import pytest

import pythonfmu  # noqa: F401  (a test dependency: fail, never skip, when missing)
import fmpy  # noqa: F401

from ldvm_cosim.coupling import CouplingDiverged, ExplicitStaggered, ImplicitIterative  # noqa: E402
from ldvm_cosim.coupling.fmu_components import AeroFmu, SectionFmu  # noqa: E402
from ldvm_cosim.fmu.section import variables as sv  # noqa: E402
from ldvm_cosim.fmu.aero import variables as av  # noqa: E402
from ldvm_cosim.fmu.build import interface_dir  # noqa: E402
from ldvm_cosim.fmu.aero.parameters import solver_config  # noqa: E402
from ldvm_cosim.fmu.section.parameters import typical_section  # noqa: E402
from ldvm_cosim.fmu.ssp import component_parameters, fixed_step_experiment  # noqa: E402
from ldvm_cosim.fmu.testing import built_fmu  # noqa: E402

SSD = interface_dir() / "systems" / "aeroelastic.ssd"


def ssd_case():
    """(aero parameters, section parameters, step, number of steps) as the SSP file gives them."""
    params = component_parameters(SSD)
    start, stop, step = fixed_step_experiment(SSD)
    assert start == 0.0
    return params["aero"], params["section"], step, int(round(stop / step))


AERO, SECTION, STEP, N_STEPS = ssd_case()


def full(table, given):
    values = {v.name: v.start for v in table if v.causality == "parameter"}
    values.update(given)
    return values


def python_pair():
    from ldvm_cosim.aero.solver import AeroSolver

    return AeroSolver(solver_config(full(av.VARIABLES, AERO))), typical_section(full(sv.VARIABLES, SECTION))


@pytest.fixture(scope="module")
def fmus(fmu_folder):
    folder = fmu_folder
    return built_fmu(folder, model="aero"), built_fmu(folder, model="section")


def test_the_ssd_case_is_the_documented_one():
    assert SECTION["mu"] == 4.0 and SECTION["a"] == -0.4 and not SECTION["has_flap"]
    assert SECTION["speed_index"] < 1.5448                       # below the linear flutter speed
    assert AERO["pivot"] == pytest.approx((1 + SECTION["a"]) / 2, abs=1e-12) and AERO["hinge"] == 1.0
    assert AERO["dt"] == STEP and N_STEPS == 300
    assert SECTION["alpha0"] == pytest.approx(math.radians(2.0))


@pytest.mark.parametrize("scheme", ["gauss-seidel", "jacobi"])
def test_explicit_master_over_the_fmus_matches_the_python_pair_bitwise(fmus, scheme):
    n = 120
    want = ExplicitStaggered(*python_pair(), scheme=scheme).run(n, STEP)
    with AeroFmu(fmus[0], AERO) as aero, SectionFmu(fmus[1], SECTION) as section:
        got = ExplicitStaggered(aero, section, scheme=scheme).run(n, STEP)
        assert section.time == pytest.approx(n * STEP) and aero.time == pytest.approx(n * STEP)
    for name in ("alpha", "alpha_dot", "h", "h_dot", "cl", "cm", "lift", "moment", "n_tev"):
        np.testing.assert_array_equal(got[name], want[name], err_msg=name)
    assert np.max(np.abs(got["alpha"])) > 0.5 * SECTION["alpha0"]   # a real response, not zeros


def test_implicit_master_over_the_fmus_matches_to_the_coupling_tolerance(fmus):
    n = 100
    want = ImplicitIterative(*python_pair()).run(n, STEP)
    with AeroFmu(fmus[0], AERO) as aero, SectionFmu(fmus[1], dict(SECTION, hold_loads=False)) as section:
        got = ImplicitIterative(aero, section).run(n, STEP)
    assert got.unconverged_steps == 0 and want.unconverged_steps == 0
    assert got.mean_iterations > 2                                  # iterated, rolled back through FMU states
    diff = float(np.max(np.abs(got["alpha"] - want["alpha"])))
    assert diff < 1e-6, diff
    assert float(np.max(np.abs(got["cl"] - want["cl"]))) < 1e-5


def test_section_fmu_holding_its_loads_refuses_a_predicted_load(fmus):
    with AeroFmu(fmus[0], AERO) as aero, SectionFmu(fmus[1], SECTION) as section:
        with pytest.raises(CouplingDiverged, match="hold_loads"):
            ExplicitStaggered(aero, section, predictor="linear").run(5, STEP)


@pytest.fixture
def system(fmus, tmp_path):
    """interface/systems/aeroelastic.ssd next to build/LdvmAero.fmu and build/LdvmSection.fmu."""
    (tmp_path / "systems").mkdir()
    (tmp_path / "build").mkdir()
    shutil.copy(SSD, tmp_path / "systems")
    for path in fmus:
        shutil.copy(path, tmp_path / "build" / path.name)
    return tmp_path / "systems" / SSD.name


def test_libcosimpy_runs_the_aeroelastic_ssd_as_the_jacobi_master(system):
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
    from libcosimpy.CosimObserver import CosimObserver

    log_output_level(CosimLogLevel.WARNING)
    execution = CosimExecution.from_ssp_file(str(system))
    assert execution.num_slaves() == 2
    aero = execution.slave_index_from_instance_name("aero")
    section = execution.slave_index_from_instance_name("section")
    observer = CosimObserver.create_last_value()
    execution.add_observer(observer)
    motion_vrs = [sv.vr_of(n) for n in ("alpha", "h")]
    rows = []
    for _ in range(N_STEPS):
        assert execution.step()
        rows.append(observer.last_real_values(section, motion_vrs)
                    + observer.last_real_values(aero, [av.vr_of("Cl"), av.vr_of("lift")]))
    got = np.array(rows)

    jacobi = ExplicitStaggered(*python_pair(), scheme="jacobi").run(N_STEPS, STEP)
    serial = ExplicitStaggered(*python_pair(), scheme="gauss-seidel").run(N_STEPS, STEP)
    d_alpha = float(np.max(np.abs(got[:, 0] - jacobi["alpha"])))
    assert d_alpha < 1e-12, d_alpha
    assert float(np.max(np.abs(got[:, 1] - jacobi["h"]))) < 1e-12
    assert float(np.max(np.abs(got[:, 2] - jacobi["cl"]))) < 1e-10
    np.testing.assert_allclose(got[:, 3], jacobi["lift"], rtol=0, atol=1e-10)
    # ... and not the serial (Gauss-Seidel) scheme, which differs by a one-step lag of the motion
    assert float(np.max(np.abs(got[:, 0] - serial["alpha"]))) > 1e-4
    # the documented behaviour: the aerofoil started at alpha0 (libcosim propagated the section's
    # initial outputs during initialisation), and the response decays below the flutter speed
    assert got[0, 2] > 0.0
    alpha0 = SECTION["alpha0"]
    assert np.max(np.abs(got[: N_STEPS // 4, 0])) > 0.9 * alpha0
    assert np.max(np.abs(got[-N_STEPS // 4:, 0])) < 0.05 * alpha0
