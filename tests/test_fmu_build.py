"""Building LdvmAero.fmu: validation, the completed modelDescription, the CLI, the docs table."""

import os
import subprocess
import sys
import xml.etree.ElementTree as ET
import zipfile
from pathlib import Path

import pytest

import pythonfmu  # noqa: F401  (a test dependency: fail, never skip, when missing)
import fmpy  # noqa: F401  (a test dependency: fail, never skip, when missing)

from ldvm_cosim.fmu.testing import built_fmu  # noqa: E402
from ldvm_cosim.fmu.aero.variables import BY_NAME, OUTPUT_NAMES, VARIABLES  # noqa: E402


@pytest.fixture(scope="module")
def fmu(fmu_folder):
    return built_fmu(fmu_folder)


def _md(fmu):
    with zipfile.ZipFile(fmu) as z:
        return ET.fromstring(z.read("modelDescription.xml"))


def test_fmpy_validation_passes(fmu):
    from fmpy.validation import validate_fmu

    assert validate_fmu(str(fmu)) == []


def test_fmpy_validate_command_line(fmu):
    """The `fmpy validate` CLI (what a user would run) reports no problem."""
    fmpy_cli = Path(sys.executable).with_name("fmpy")
    cmd = [str(fmpy_cli)] if fmpy_cli.exists() else [sys.executable, "-m", "fmpy"]
    out = subprocess.run(cmd + ["validate", str(fmu)], capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stdout + out.stderr
    assert "No problems found" in out.stdout


def test_project_checks_pass(fmu):
    from ldvm_cosim.fmu.validate import validate_fmu

    assert validate_fmu(fmu) == []


def test_model_structure_is_complete(fmu):
    root = _md(fmu)
    names = [sv.get("name") for sv in root.find("ModelVariables")]
    assert names == [v.name for v in VARIABLES]
    outputs = [int(u.get("index")) for u in root.find("ModelStructure/Outputs")]
    initial = [int(u.get("index")) for u in root.find("ModelStructure/InitialUnknowns")]
    expected = [names.index(n) + 1 for n in OUTPUT_NAMES]
    assert outputs == expected and initial == expected
    # no direct feedthrough: outputs change only in doStep
    assert all(u.get("dependencies") == "" for u in root.find("ModelStructure/Outputs"))


def test_every_variable_documented_with_units(fmu):
    root = _md(fmu)
    units = {u.get("name") for u in root.find("UnitDefinitions")}
    for sv in root.find("ModelVariables"):
        var = BY_NAME[sv.get("name")]
        assert sv.get("description") and sv.get("causality") and sv.get("variability")
        typed = sv.find(var.type)
        if var.type == "Real":
            assert typed.get("unit") in units, var.name
    assert _md(fmu).find("ModelVariables/ScalarVariable[@name='alpha']/Real").get("displayUnit") == "deg"


def test_capabilities(fmu):
    cs = _md(fmu).find("CoSimulation")
    for flag in ("canGetAndSetFMUstate", "canSerializeFMUstate", "canHandleVariableCommunicationStepSize"):
        assert cs.get(flag) == "true"
    assert cs.get("modelIdentifier") == "LdvmAero"


def test_contents_of_the_archive(fmu):
    with zipfile.ZipFile(fmu) as z:
        names = set(z.namelist())
        slave = z.read("resources/ldvm_cosim_aero_slave.py").decode()
    assert "binaries/linux64/LdvmAero.so" in names
    assert "resources/slavemodule.txt" in names
    assert "resources/ldvm_cosim_aero_impl.py" in names
    assert "resources/ldvm_cosim/aero/solver.py" in names          # the bundled package
    assert "resources/ldvm_cosim_fmu.json" in names
    assert "documentation/index.html" in names
    cache = [n for n in names if "__pycache__" in n]
    assert all(n.endswith((".nbi", ".nbc")) for n in cache)  # numba's cache only, no bytecode
    assert any("/substep.solve-" in n for n in cache) and any("/kernels._block-" in n for n in cache)
    assert "\nclass " not in slave  # the entry module (executed per instance) defines no class


def test_guid_depends_on_content_only(tmp_path, fmu):
    from ldvm_cosim.fmu.build import build_fmu

    again = build_fmu(tmp_path / "again.fmu", precompile=False)  # numba's cache is not content
    assert _md(again).get("guid") == _md(fmu).get("guid")
    plain = build_fmu(tmp_path / "plain.fmu", bundle_package=False)
    assert _md(plain).get("guid") != _md(fmu).get("guid")


def test_building_leaves_no_slave_module_behind(tmp_path):
    """pythonfmu's builder imports the slave; the build undoes it, so that an FMU loaded later in the
    same process imports its own copy from resources/. Checked in a fresh interpreter: in this one an
    earlier test may have loaded an FMU, whose copies of those modules rightly stay."""
    code = ("import sys; from ldvm_cosim.fmu.build import IMPL_MODULE, SLAVE_MODULE, build_fmu; "
            f"build_fmu({str(tmp_path / 'a.fmu')!r}, precompile=False); "
            "print([m for m in (SLAVE_MODULE, IMPL_MODULE) if m in sys.modules])")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=300)
    assert out.returncode == 0, out.stderr
    assert out.stdout.strip().splitlines()[-1] == "[]"


def test_cli_build_and_validate(tmp_path, capsys):
    from ldvm_cosim.commands import fmu as fmu_cmd
    import argparse

    parser = argparse.ArgumentParser(prog="ldvm-cosim")
    fmu_cmd.register(parser.add_subparsers(dest="command"))
    out = tmp_path / "cli" / "Aero.fmu"
    # the precompiled build is the fixture's (built_fmu); here the command line itself
    args = parser.parse_args(["fmu", "build", "-o", str(out), "--no-precompile"])
    assert args.func(args) == 0 and out.is_file()
    assert not any(n.endswith((".nbi", ".nbc")) for n in zipfile.ZipFile(out).namelist())
    args = parser.parse_args(["fmu", "validate", str(out)])
    assert args.func(args) == 0
    assert "valid" in capsys.readouterr().out
    broken = tmp_path / "broken.fmu"
    with zipfile.ZipFile(out) as zin, zipfile.ZipFile(broken, "w") as zout:
        for item in zin.infolist():
            data = zin.read(item.filename)
            if item.filename == "modelDescription.xml":
                data = data.replace(b"<InitialUnknowns>", b"<!--").replace(b"</InitialUnknowns>", b"-->")
            zout.writestr(item, data)
    args = parser.parse_args(["fmu", "validate", str(broken)])
    assert args.func(args) == 1


def test_cli_build_precompiles_the_aerofoil_unless_told_not_to(tmp_path, monkeypatch):
    """Without --no-precompile the command asks for the precompiled aerofoil (the slow part, which
    the fixture's build exercises); with it, not."""
    import argparse

    from ldvm_cosim.commands import fmu as fmu_cmd
    from ldvm_cosim.fmu import build as build_module

    calls = []

    def fake_build(dest, **kw):
        calls.append(kw)
        path = tmp_path / f"{len(calls)}.fmu"
        path.write_bytes(b"x")
        return path

    monkeypatch.setattr(build_module, "build_fmu", fake_build)
    parser = argparse.ArgumentParser(prog="ldvm-cosim")
    fmu_cmd.register(parser.add_subparsers(dest="command"))
    for extra, expected in (([], True), (["--no-precompile"], False)):
        args = parser.parse_args(["fmu", "build", "--no-validate", "-o", str(tmp_path / "A.fmu"), *extra])
        assert args.func(args) == 0
        assert calls[-1]["precompile"] is expected and calls[-1]["model"] == "aero"


def test_variables_md_is_current():
    from ldvm_cosim.fmu.docs import variables_md_is_current

    assert variables_md_is_current(), "run: ldvm-cosim fmu variables --write"


def test_required_variables_exist():
    from ldvm_cosim.fmu.validate import REQUIRED

    for name, (causality, type_name) in REQUIRED.items():
        assert (BY_NAME[name].causality, BY_NAME[name].type) == (causality, type_name)


def test_a_fresh_extraction_compiles_nothing(tmp_path, fmu):
    """The FMU ships the bundled solver's numba cache: a host that extracts it to a new folder and
    steps it (sub-steps, LEVs, a saved and restored state, a wake past the parallel pass's
    threshold) finds every compiled function there, so numba writes nothing into the extraction's
    cache (a compile would add or rewrite an index)."""
    folder = tmp_path / "x"
    with zipfile.ZipFile(fmu) as z:
        z.extractall(folder)
    package = folder / "resources" / "ldvm_cosim"

    def cache_files():
        return {str(p.relative_to(package)): p.read_bytes() for p in package.rglob("__pycache__/*.nb[ic]")}

    before = cache_files()
    assert any(n.startswith("aero/__pycache__/substep.") for n in before), sorted(before)[:5]
    user_cache = tmp_path / "user-cache"
    code = f"""
import math, sys
from fmpy import read_model_description
from fmpy.fmi2 import FMU2Slave
d = {str(folder)!r}
md = read_model_description(d)
s = FMU2Slave(guid=md.guid, unzipDirectory=d, modelIdentifier="LdvmAero", instanceName="a")
s.instantiate(); s.setupExperiment(startTime=0.0)
vr = {{v.name: v.valueReference for v in md.modelVariables}}
s.setReal([vr["lesp_crit"], vr["dt"]], [0.05, 0.015]); s.setBoolean([vr["lev_shedding"]], [True])
s.enterInitializationMode(); s.exitInitializationMode()
t = 0.0
for k in range(40):
    s.setReal([vr["alpha"], vr["alpha_dot"]], [0.3 * k / 40, 0.5])
    s.doStep(t, 0.03 if k % 5 == 0 else 0.015); t += 0.03 if k % 5 == 0 else 0.015
    if k == 20:
        st = s.getFMUstate(); s.setFMUstate(st); s.freeFMUstate(st)
k = 0
while sum(s.getInteger([vr["n_tev"], vr["n_lev"]])) < 650 and k < 2000:
    k += 1
    s.setReal([vr["alpha"], vr["alpha_dot"]], [0.3 * math.sin(0.03 * k), 0.3 * math.cos(0.03 * k)])
    s.doStep(t, 0.015); t += 0.015
assert sum(s.getInteger([vr["n_tev"], vr["n_lev"]])) >= 650  # past the parallel threshold (400k pairs)
assert "ldvm_cosim" in sys.modules and sys.modules["ldvm_cosim"].__file__.startswith(d), sys.modules["ldvm_cosim"].__file__
s.terminate(); s.freeInstance()
"""
    env = {k: v for k, v in os.environ.items() if k != "NUMBA_CACHE_DIR"}
    env["XDG_CACHE_HOME"] = str(user_cache)  # the bundle must not use the user's cache folder either
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=300, env=env)
    assert out.returncode == 0, out.stderr[-3000:]
    assert not any(user_cache.rglob("*.nb[ic]")), "the bundle compiled into the user's cache"
    after = cache_files()
    assert sorted(after) == sorted(before), sorted(set(after) ^ set(before))
    assert all(after[n] == before[n] for n in before), [n for n in before if after[n] != before[n]]
