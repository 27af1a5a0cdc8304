"""The FMU under other masters: libcosimpy (Open Simulation Platform) from the SSP system in
interface/systems/, and a small C host (a non-Python process embedding CPython)."""

import os
import shutil
import subprocess
import sys
import sysconfig
import zipfile
from pathlib import Path

import numpy as np
import pytest

import pythonfmu  # noqa: F401  (a test dependency: fail, never skip, when missing)
import fmpy  # noqa: F401  (a test dependency: fail, never skip, when missing)

from ldvm_cosim import BodyState, SolverConfig  # noqa: E402
from ldvm_cosim.fmu.build import interface_dir  # noqa: E402
from ldvm_cosim.fmu.testing import built_fmu  # noqa: E402
from ldvm_cosim.fmu.aero.variables import vr_of  # noqa: E402


@pytest.fixture(scope="module")
def fmu(fmu_folder):
    return built_fmu(fmu_folder)


@pytest.fixture
def system(fmu, tmp_path):
    """interface/systems/aero_only.ssd next to a build/LdvmAero.fmu, as in the source tree."""
    (tmp_path / "systems").mkdir()
    (tmp_path / "build").mkdir()
    shutil.copy(interface_dir() / "systems" / "aero_only.ssd", tmp_path / "systems")
    shutil.copy(fmu, tmp_path / "build" / "LdvmAero.fmu")
    return tmp_path / "systems" / "aero_only.ssd"


def _reference(states, h):
    from ldvm_cosim.aero.solver import AeroSolver

    solver = AeroSolver(SolverConfig(hinge=0.75, pivot=0.25, dt=0.015))
    solver.reset(states[0])
    return [solver.step(s, h) for s in states[1:]]


def test_libcosimpy_runs_the_ssp_system(system):
    import libcosimpy as libcosim
    del libcosim
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
    from libcosimpy.CosimManipulator import CosimManipulator
    from libcosimpy.CosimObserver import CosimObserver

    log_output_level(CosimLogLevel.WARNING)
    execution = CosimExecution.from_ssp_file(str(system))
    assert execution.num_slaves() == 1
    aero = execution.slave_index_from_instance_name("aero")
    observer = CosimObserver.create_last_value()
    execution.add_observer(observer)
    manipulator = CosimManipulator.create_override()
    execution.add_manipulator(manipulator)

    # the SSP sets alpha = 0.05 (initial value of the input); then drive a harmonic pitch, giving
    # before each step the state at the END of that step
    h = 0.03  # the system's base step
    n = 40
    t = np.arange(n + 1) * h
    alpha = 0.05 + 0.05 * np.sin(1.5 * t)
    alpha_dot = 0.075 * np.cos(1.5 * t)
    alpha_dot[0] = 0.0  # the SSP gives no alpha_dot: it stays 0 at initialisation
    cl, n_tev = [], []
    for k in range(n):
        manipulator.slave_real_values(aero, [vr_of("alpha"), vr_of("alpha_dot")], [alpha[k + 1], alpha_dot[k + 1]])
        assert execution.step()
        cl.append(observer.last_real_values(aero, [vr_of("Cl")])[0])
        n_tev.append(observer.last_integer_values(aero, [vr_of("n_tev")])[0])
    states = [BodyState(alpha=float(a), alpha_dot=float(ad)) for a, ad in zip(alpha, alpha_dot)]
    want = _reference(states, h)
    np.testing.assert_allclose(cl, [w.cl for w in want], rtol=0, atol=1e-12)
    assert n_tev == [w.n_tev for w in want] and n_tev[-1] == 2 * n  # two sub-steps per step


def _libpython():
    name = sysconfig.get_config_var("INSTSONAME") or ""
    libdir = sysconfig.get_config_var("LIBDIR") or ""
    path = Path(libdir) / name
    return path if ".so" in name and path.is_file() else None


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="linux64 binary only")
def test_c_host_runs_the_fmu(fmu, tmp_path):
    cc = shutil.which("cc") or shutil.which("gcc")
    libpython = _libpython()
    assert cc is not None, "the C host test needs a C compiler (gcc)"
    assert libpython is not None and libpython.is_file(), "the C host test needs a shared libpython"
    exe = tmp_path / "ldvm_host"
    src = interface_dir() / "hosts" / "c" / "ldvm_host.c"
    subprocess.run([cc, "-O2", "-o", str(exe), str(src), "-ldl", "-lm"], check=True, capture_output=True, timeout=120)
    folder = tmp_path / "LdvmAero"
    with zipfile.ZipFile(fmu) as z:
        z.extractall(folder)
    site = sysconfig.get_paths()["purelib"]
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "PYTHONHOME")}
    env["PYTHONPATH"] = os.pathsep.join(p for p in {site, sysconfig.get_paths()["platlib"]})
    n, h = 12, 0.03
    out = subprocess.run([str(exe), str(libpython), str(folder), str(n), repr(h)], capture_output=True, text=True,
                         timeout=300, env=env, cwd=tmp_path)
    assert out.returncode == 0, out.stdout + out.stderr
    rows = [line.split() for line in out.stdout.strip().splitlines()]
    assert len(rows) == n
    assert "/resources/ldvm_cosim/__init__.py" in out.stderr  # the bundled package, in a non-Python host
    t = [(k) * h for k in range(n + 1)]
    states = [BodyState(alpha=0.05 * np.sin(tk), alpha_dot=0.05 * np.cos(tk)) for tk in t]
    states[0] = BodyState(alpha=0.0, alpha_dot=0.05)
    want = _reference_flat(states, h)
    got_cl = np.array([float(r[1]) for r in rows])
    np.testing.assert_allclose(got_cl, [w.cl for w in want], rtol=0, atol=1e-12)
    assert [int(r[3]) for r in rows] == [w.n_tev for w in want]


def _reference_flat(states, h):
    from ldvm_cosim.aero.solver import AeroSolver

    solver = AeroSolver(SolverConfig(dt=0.015))
    solver.reset(states[0])
    return [solver.step(s, h) for s in states[1:]]
