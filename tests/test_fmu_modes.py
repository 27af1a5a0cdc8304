"""Modal camber through the FMU: the n_modes / mode_j parameters, the q_j, q_dot_j inputs and the
q_force_j outputs give the Python API's loads; fmpy's validation stays clean; bad shapes and
inputs are reported naming the parameter or field."""

import math

import numpy as np
import pytest

import pythonfmu  # noqa: F401  (a test dependency: fail, never skip, when missing)
import fmpy  # noqa: F401

from ldvm_cosim import AeroSolver, BodyState, SolverConfig
from ldvm_cosim.fmu.aero.adapter import AeroAdapter
from ldvm_cosim.fmu.aero.parameters import mode_spec, solver_config
from ldvm_cosim.fmu.aero.variables import BY_NAME, MAX_MODES
from ldvm_cosim.fmu.drive import SlaveSession
from ldvm_cosim.fmu.testing import built_fmu

PARAMS = {"n_modes": 2, "mode_1": "chebyshev 2", "mode_2": "beam 1 clamped_le", "hinge": 0.75}


@pytest.fixture(scope="module")
def fmu(fmu_folder):
    return built_fmu(fmu_folder)


def _q(t):
    return (0.01 * math.sin(2 * t), 0.005 * math.cos(3 * t)), (0.02 * math.cos(2 * t), -0.015 * math.sin(3 * t))


def test_fmpy_validation_is_clean_with_the_mode_variables(fmu):
    from fmpy.validation import validate_fmu
    from ldvm_cosim.fmu.validate import validate_fmu as project_validate

    assert validate_fmu(str(fmu)) == []
    assert project_validate(fmu) == []
    for j in range(1, MAX_MODES + 1):
        assert BY_NAME[f"q_{j}"].unit == "1" and BY_NAME[f"q_dot_{j}"].unit == "1/s"
        assert BY_NAME[f"q_force_{j}"].causality == "output" and BY_NAME[f"mode_{j}"].type == "String"


def test_the_fmu_gives_the_python_apis_modal_loads(fmu):
    cfg = SolverConfig(hinge=0.75, modes=({"kind": "chebyshev", "n": 2},
                                          {"kind": "beam", "n": 1, "support": "clamped_le"}))
    s = AeroSolver(cfg)
    s.reset(BodyState(q=_q(0.0)[0], q_dot=_q(0.0)[1]))
    h = 0.03  # two sub-steps a communication step
    with SlaveSession(fmu, parameters=PARAMS) as fs:
        q, qd = _q(0.0)
        fs.initialise(q_1=q[0], q_2=q[1], q_dot_1=qd[0], q_dot_2=qd[1])
        for k in range(1, 21):
            q, qd = _q(k * h)
            beta = 0.01 * math.sin(k * h)
            assert fs.step(h, beta=beta, q_1=q[0], q_2=q[1], q_dot_1=qd[0], q_dot_2=qd[1], q_3=5.0)
            want = s.step(BodyState(beta=beta, q=q, q_dot=qd), h)
            got = fs.get("Cl", "Ch", "q_force_1", "q_force_2", "q_force_3")
            np.testing.assert_allclose(got, [want.cl, want.ch, *want.q_force, 0.0], rtol=0, atol=1e-12)
        # a non-finite modal coordinate is refused naming it, and the step can be retried
        assert not fs.step(h, q_1=math.nan)
        assert any("BodyState.q[0]" in m for _, _, m in fs.messages)
        assert fs.step(h, q_1=q[0])


def test_mode_parameters_map_onto_the_configuration():
    assert mode_spec("beam, 2, free_free") == {"kind": "beam", "n": 2, "support": "free_free"}
    assert mode_spec("polynomial:0") == {"kind": "polynomial", "n": 0}
    a = AeroAdapter()
    p = a.parameters()
    assert solver_config(p).modes == ()
    cfg = solver_config({**p, **PARAMS})
    assert [m.as_dict() for m in cfg.modes] == [{"kind": "chebyshev", "n": 2},
                                                {"kind": "beam", "n": 1, "support": "clamped_le"}]
    for bad, needle in (({"n_modes": 5}, "n_modes"), ({"n_modes": 1, "mode_1": ""}, "mode_1"),
                        ({"n_modes": 2, "mode_1": "chebyshev 2", "mode_2": "beam 1 pinned"}, "mode_2")):
        with pytest.raises(ValueError, match=f"parameter {needle}"):
            solver_config({**p, **bad})


def test_a_mode_shape_from_a_csv_table(tmp_path):
    """``mode_j = "table PATH"``: a CSV of x/c, η/c (header optional) becomes the same table shape
    as the API's; a missing file or a bad table is an error naming the parameter."""
    from ldvm_cosim.aero.modes import Table
    from ldvm_cosim.fmu.aero.variables import VARIABLES

    x = np.linspace(0.0, 1.0, 21)
    path = tmp_path / "parabola.csv"
    path.write_text("x_over_c,eta_over_c\n" + "".join(f"{float(a)!r},{float(a * a)!r}\n" for a in x))
    defaults = {v.name: v.start for v in VARIABLES if v.causality == "parameter"}
    cfg = solver_config({**defaults, "n_modes": 1, "mode_1": f"table {path}"})
    assert cfg.modes == (Table(tuple(x), tuple(x * x)),)
    with pytest.raises(ValueError, match=r"parameter mode_2 = 'table .*nowhere.csv': cannot read the file"):
        mode_spec(f"table {tmp_path / 'nowhere.csv'}", "mode_2")
    bad = tmp_path / "short.csv"
    bad.write_text("0,0\n0.5,0.1\n1,0\n")
    with pytest.raises(ValueError, match=r"parameter mode_1 = 'table .*short.csv': .*lengths >= 4"):
        mode_spec(f"table {bad}", "mode_1")
    with pytest.raises(ValueError, match="give the CSV file's path"):
        mode_spec("table", "mode_1")
