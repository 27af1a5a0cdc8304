"""Sweep files: expansion of the grid, the keys of the points, and clear errors for bad files."""

import pytest

from ldvm_cosim.sweep import case_key, parse_sweep
from ldvm_cosim.sweep.build import build_case

BASE = """
[solver]
pivot = 0.3333333333333333
lesp_crit = 0.2

[motion]
kind = "anderson"
h0 = 0.75
alpha0_deg = 15.0
psi_deg = 90.0
strouhal = 0.27

[run]
cycles = 3
steps_per_cycle = 40
"""


def spec(sweep_text, base=BASE, check=True):
    return parse_sweep(base + sweep_text, check=check)


def test_grid_is_the_product_and_zip_varies_together():
    s = spec("""
[sweep]
motion.beta_amp_deg = [0.0, 5.0, 10.0]
solver.hinge = [0.5, 0.7]

[[sweep.zip]]
motion.h0 = [0.25, 0.75]
motion.strouhal = [0.254, 0.27]
""")
    assert len(s) == 3 * 2 * 2
    pairs = {(p.params["motion.h0"], p.params["motion.strouhal"]) for p in s.points}
    assert pairs == {(0.25, 0.254), (0.75, 0.27)}
    p = s.points[0]
    assert p.case["motion"]["beta_amp_deg"] == 0.0 and p.case["solver"]["hinge"] == 0.5
    assert p.case["solver"]["pivot"] == pytest.approx(1 / 3)  # the base case is kept
    assert len({q.key for q in s.points}) == len(s)


def test_none_unsets_a_key_of_the_base_case():
    s = spec('[sweep]\nsolver.lesp_crit = ["none", 0.11]\n')
    off, on = s.points
    assert "lesp_crit" not in off.case["solver"] and off.params["solver.lesp_crit"] is None
    assert on.case["solver"]["lesp_crit"] == 0.11
    cfg = build_case(off.case)[0].config
    assert cfg.lesp_crit is None


def test_nested_table_keys_and_quoted_keys_are_the_same():
    a = spec('[sweep]\nsolver.wake.remove_beyond = [10.0]\n')
    b = spec('[sweep]\n"solver.wake.remove_beyond" = [10.0]\n')
    assert a.points[0].key == b.points[0].key
    assert build_case(a.points[0].case)[0].config.wake.remove_beyond == 10.0


def test_case_key_is_stable_and_ignores_int_float_and_order():
    c1 = {"motion": {"h0": 1, "kind": "anderson"}, "run": {"cycles": 3}}
    c2 = {"run": {"cycles": 3.0}, "motion": {"kind": "anderson", "h0": 1.0}}
    assert case_key(c1) == case_key(c2)
    assert case_key(c1) != case_key({"motion": {"h0": 1.5, "kind": "anderson"}, "run": {"cycles": 3}})
    assert len(case_key(c1)) == 16


def test_steps_per_cycle_sets_the_time_step_and_max_dt_caps_it():
    s = spec("[sweep]\nmotion.strouhal = [0.27]\n")
    case, _ = build_case(s.points[0].case)
    assert case.config.dt == pytest.approx(case.period / 40)
    assert case.n_steps == 120
    s = parse_sweep(BASE.replace("steps_per_cycle = 40", "steps_per_cycle = 40\nmax_dt = 0.05")
                    + "[sweep]\nmotion.strouhal = [0.27]\n")
    case, _ = build_case(s.points[0].case)
    assert case.config.dt <= 0.05 and case.n_steps == 3 * round(case.period / case.config.dt)


@pytest.mark.parametrize("sweep_text,match", [
    ("[sweep]\nmotion.strouhal = 0.3\n", r"motion\.strouhal = 0\.3: must be a non-empty list"),
    ("[sweep]\nmotion.strouhal = []\n", "non-empty list"),
    ("[sweep]\nmotoin.h0 = [0.5]\n", r"'motoin\.h0' must be section\.name with section one of"),
    ("[sweep]\nstrouhal = [0.5]\n", r"'strouhal' must be section\.name"),
    ("[sweep]\nmotion.strouhal = [[0.1, 0.2]]\n", "must be a number, a string or a boolean"),
    ("[sweep]\nmotion.bogus = [1.0]\n", r"point 0 \(motion\.bogus = 1\.0\): motion \(anderson\): unknown keys \['bogus'\]"),
    ("[sweep]\nmotion.strouhal = [0.2, -0.3]\n", r"point 1 \(motion\.strouhal = -0\.3\): anderson: strouhal = -0\.3"),
    ("[sweep]\nsolver.hinge = [0.7, 1.5]\n", r"point 1 \(solver\.hinge = 1\.5\): SolverConfig\.hinge = 1\.5"),
    ("[sweep]\nsolver.pivto = [0.3]\n", r"case \[solver\]: unknown keys \['pivto'\]"),
    ("[sweep]\nmotion.h0 = [0.5]\n[[sweep.zip]]\nmotion.h0 = [0.25]\n", r"\['motion\.h0'\] swept twice"),
    ("[sweep]\n[[sweep.zip]]\nmotion.h0 = [0.25, 0.75]\nmotion.strouhal = [0.2]\n", "equal lengths"),
    ("[sweep]\n", "lists no parameters"),
    ("[sweep]\nmotion.strouhal = [0.2, 0.2]\n", "duplicate points"),
    ("[sweep]\nanalysis.cycles = [[2, 3]]\n", "must be a number"),
    ("[sweep]\nanalysis.cycles = [\"all\"]\n", r"\[analysis\] cycles = 'all'"),
    ("[sweep]\nrun.steps_per_cycle = [2.5]\n", r"\[run\] steps_per_cycle = 2\.5: must be an integer >= 4"),
])
def test_bad_sweep_files_name_the_key_and_value(sweep_text, match):
    with pytest.raises(ValueError, match=match):
        spec(sweep_text)


def test_file_level_errors():
    with pytest.raises(ValueError, match="not valid TOML"):
        parse_sweep("[sweep\n")
    with pytest.raises(ValueError, match=r"a \[sweep\] section"):
        parse_sweep(BASE)
    with pytest.raises(ValueError, match=r"\[recording\] is not supported"):
        parse_sweep(BASE + "[recording]\npath = 'x.mcap'\n[sweep]\nmotion.h0 = [1.0]\n")
    with pytest.raises(ValueError, match=r"unknown sections \['swep'\]"):
        parse_sweep(BASE + "[swep]\nmotion.h0 = [1.0]\n")
    with pytest.raises(ValueError, match=r"\[analysis\]: unknown keys \['cycels'\]"):
        parse_sweep(BASE + "[analysis]\ncycels = 'auto'\n[sweep]\nmotion.h0 = [1.0]\n")
    with pytest.raises(ValueError, match=r"max_dt needs \[run\] steps_per_cycle"):
        parse_sweep(BASE.replace("steps_per_cycle = 40", "max_dt = 0.1") + "[sweep]\nmotion.h0 = [1.0]\n")
    with pytest.raises(ValueError, match="needs a periodic motion"):
        parse_sweep("[motion]\nkind = 'constant'\n[run]\nn_steps = 5\n[sweep]\nmotion.alpha_deg = [1.0]\n")


def test_load_sweep_missing_file(tmp_path):
    from ldvm_cosim.sweep import load_sweep

    with pytest.raises(FileNotFoundError, match="no such file"):
        load_sweep(tmp_path / "nope.toml")
