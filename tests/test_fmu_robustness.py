"""No crash of the host, ever: bad inputs, bad parameters, misuse, many instances, printf loggers.

Memory bound (documented in interface/README.md): over 1,000 instantiate / initialise / step /
terminate / free cycles in one process the resident set may grow by at most 16 MiB (measured:
about 3 MiB, i.e. ~3 KiB per cycle, all of it in pythonfmu 0.7.0's C++ layer and fmpy's library
loading; no Python object of the FMU survives its instance).
"""

import gc
import json
import math
import subprocess
import sys
import textwrap

import pytest

import pythonfmu  # noqa: F401  (a test dependency: fail, never skip, when missing)
import fmpy as fmpy

from ldvm_cosim.fmu.drive import SlaveSession  # noqa: E402
from ldvm_cosim.fmu.testing import built_fmu  # noqa: E402

RSS_BOUND_MIB = 16.0


@pytest.fixture(scope="module")
def fmu(fmu_folder):
    return built_fmu(fmu_folder)


@pytest.fixture(scope="module")
def extracted(fmu):
    from fmpy import extract, read_model_description

    folder = extract(str(fmu))
    yield folder, read_model_description(folder)
    import shutil

    shutil.rmtree(folder, ignore_errors=True)


def _session(extracted, **kw):
    folder, md = extracted
    return SlaveSession(None, unzip_dir=folder, model_description=md, **kw)


def _rss_mib():
    with open("/proc/self/status") as f:
        for line in f:
            if line.startswith("VmRSS:"):
                return int(line.split()[1]) / 1024.0
    return math.nan


def _last(session, status=None):
    msgs = [m for m in session.messages if status is None or m[0] == status]
    return msgs[-1][2] if msgs else ""


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="reads /proc/self/status")
def test_thousand_instances_without_crash_or_growth(extracted):
    def cycle(i):
        s = _session(extracted, instance_name=f"cycle{i}", logging_on=(i % 2 == 0))
        if i % 3:  # also free instances that were never initialised
            s.initialise(alpha=0.0)
            assert s.step(0.015, alpha=0.01)
        s.close()

    def alive():
        return sum(type(o).__name__ in ("LdvmAero", "AeroAdapter", "AeroSolver") for o in gc.get_objects())

    for i in range(30):  # warm-up: imports, numba dispatch, allocator pools
        cycle(i)
    gc.collect()
    objects_before = alive()
    before = _rss_mib()
    paths_before = len(sys.path)
    for i in range(1000):
        cycle(i)
    gc.collect()
    growth = _rss_mib() - before
    print(f"RSS growth over 1000 cycles: {growth:.2f} MiB")
    assert growth < RSS_BOUND_MIB
    assert len(sys.path) <= paths_before  # pythonfmu adds resources/ per instance; the slave tidies it
    assert alive() <= objects_before  # no slave, adapter or solver of the FMU survives its instance


@pytest.mark.parametrize(
    "inputs, needle",
    [
        ({"alpha": math.nan}, "alpha = nan"),
        ({"beta_dot": math.inf}, "beta_dot = inf"),
        ({"alpha": 2.0}, "alpha = 2.0"),        # beyond the default 80 deg
        ({"beta": -1.2}, "beta = -1.2"),        # beyond the default 60 deg
    ],
)
def test_bad_input_fails_the_step_and_the_instance_continues(extracted, inputs, needle):
    with _session(extracted) as s, _session(extracted, instance_name="clean") as clean:
        for x in (s, clean):
            x.initialise()
            for k in range(5):
                assert x.step(0.015, alpha=0.01 * k)
        saved = s.get_state()
        assert not s.step(0.015, **inputs)
        status, category, text = s.messages[-1]
        assert status == 2 and category == "logStatusDiscard"  # fmi2Discard
        assert needle in text and "unchanged" in text
        assert s.get("last_error") == text
        assert s.get("solver_steps") == 5 and s.time == pytest.approx(5 * 0.015)
        # roll back (what a master does after a failed step), then continue like the clean instance
        s.set_state(saved)
        s.free_state(saved)
        good = {"alpha": 0.05, "beta": 0.0, "alpha_dot": 0.0, "beta_dot": 0.0}
        assert s.step(0.015, **good) and clean.step(0.015, **good)
        assert s.get("Cl", "Cm", "n_tev") == clean.get("Cl", "Cm", "n_tev")
        assert s.get("last_error") == ""


def test_failed_step_without_rollback_leaves_state_untouched(extracted):
    with _session(extracted) as s:
        s.initialise()
        assert s.step(0.015, alpha=0.02)
        cl = s.get("Cl")
        assert not s.step(0.015, alpha=math.nan)
        assert s.get("Cl") == cl
        assert s.step(0.015, alpha=0.03)  # no rollback needed: the solver state was not touched


def test_non_positive_step_size_fails(extracted):
    with _session(extracted) as s:
        s.initialise()
        assert not s.step(0.0, alpha=0.01)
        assert "dt = 0.0" in _last(s, 2)
        assert not s.step(-0.01, alpha=0.01)
        assert s.step(0.015, alpha=0.01)


def test_wrong_communication_point_fails(extracted):
    with _session(extracted) as s:
        s.initialise()
        s.time = 1.0  # a master that lost track of time
        assert not s.step(0.015, alpha=0.01)
        assert "the instance is at t=0.0" in _last(s, 2)


@pytest.mark.parametrize(
    "params, needle",
    [
        ({"n_fourier": 200}, "n_fourier = 200"),
        ({"pivot": 5.0}, "pivot = 5.0"),
        ({"scheme": "fancy"}, "scheme = 'fancy'"),
        ({"foil": "NACA9"}, "foil"),
        ({"wake_merge_beyond": 2.0, "wake_merge_tolerance": -1.0}, "wake_merge_tolerance"),
        ({"snapshot_every": -3}, "snapshot_every = -3"),
    ],
)
def test_bad_parameter_is_reported_and_every_step_fails(extracted, params, needle):
    with _session(extracted, parameters=params) as s:
        s.initialise()  # exitInitializationMode logs the error (it cannot fail without killing the instance)
        assert needle in _last(s, 3)
        for _ in range(3):
            assert not s.step(0.015, alpha=0.01)
            assert needle in s.get("last_error")


def test_fixed_parameter_cannot_change_after_initialisation(extracted):
    with _session(extracted, parameters={"pivot": 0.4}) as s:
        s.initialise()
        s.set(pivot=0.1)
        assert s.get("pivot") == 0.4
        assert "fixed after initialisation" in _last(s, 3)
        assert s.step(0.015, alpha=0.01)


def test_wrong_value_references_do_not_crash(extracted):
    with _session(extracted) as s:
        s.initialise()
        assert math.isnan(s.fmu.getReal([9999])[0])
        assert math.isnan(s.fmu.getReal([15])[0])           # n_tev is an Integer
        s.fmu.setReal([9999], [1.0])
        s.fmu.setReal([6], [1.0])                           # Cl is an output
        assert "cannot be set" in _last(s, 3)
        assert s.step(0.015, alpha=0.01)


def test_step_after_terminate_and_before_init(extracted):
    with _session(extracted) as s:
        assert not s.step(0.015, alpha=0.01)
        assert "not initialised" in _last(s, 2)
        s.initialise()
        s.fmu.terminate()
        assert not s.step(0.015, alpha=0.01)
        assert "terminated" in _last(s, 2)


def test_unreadable_serialized_state_is_refused(extracted):
    with _session(extracted) as s:
        s.initialise()
        assert s.step(0.015, alpha=0.01)
        cl = s.get("Cl")
        from fmpy.fmi1 import FMICallException

        with pytest.raises(FMICallException) as refused:  # fmi2Error from the status gate
            s.deserialize(b"not a state at all", 0.0)
        assert refused.value.status == 3
        assert "bad magic" in _last(s, 3)
        s.time = 0.015
        assert s.get("Cl") == cl and s.step(0.015, alpha=0.02)


_PRINTF_HOST = textwrap.dedent(
    """
    import sys
    from fmpy import extract, read_model_description
    from fmpy.fmi2 import FMU2Slave
    from fmpy.fmi1 import FMICallException
    folder = extract(sys.argv[1])
    md = read_model_description(folder)
    f = FMU2Slave(guid=md.guid, unzipDirectory=folder, modelIdentifier="LdvmAero", instanceName="printf")
    f.instantiate(loggingOn=True)          # fmpy's default logger formats the message like printf
    f.setString([md.modelVariables[[v.name for v in md.modelVariables].index("foil")].valueReference],
                ["/no/such/%s%s%n%s.dat"])
    f.setupExperiment(startTime=0.0)
    f.enterInitializationMode()
    f.exitInitializationMode()
    try:
        f.doStep(0.0, 0.015)
    except FMICallException as e:
        print("failed as expected:", e.status)
    f.terminate()
    f.freeInstance()
    print("host survived")
    """
)


def test_percent_signs_in_messages_do_not_crash_a_printf_logger(fmu, tmp_path):
    script = tmp_path / "printf_host.py"
    script.write_text(_PRINTF_HOST)
    out = subprocess.run([sys.executable, str(script), str(fmu)], capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stdout + out.stderr
    assert "host survived" in out.stdout and "failed as expected: 2" in out.stdout
    assert "%s%s%n%s" in out.stdout + out.stderr  # printed literally, escaped as %%


_FRESH_HOST = textwrap.dedent(
    """
    import json, sys
    from fmpy import simulate_fmu
    messages = []
    def logger(component, instance, status, category, message):
        messages.append(message.decode())
    r = simulate_fmu(sys.argv[1], stop_time=0.15, output_interval=0.015, start_values={"alpha": 0.05},
                     debug_logging=True, logger=logger, output=["Cl", "n_tev"])
    print(json.dumps({"messages": messages, "n_tev": int(r["n_tev"][-1]),
                      "ldvm_cosim_loaded_by_host": "ldvm_cosim" in sys.modules}))
    """
)


def test_fresh_process_uses_the_bundled_package(fmu, tmp_path):
    """A host that has not imported ldvm_cosim runs the copy bundled in the FMU's resources/."""
    script = tmp_path / "fresh_host.py"
    script.write_text(_FRESH_HOST)
    env = {k: v for k, v in __import__("os").environ.items() if k != "PYTHONPATH"}
    out = subprocess.run([sys.executable, str(script), str(fmu)], capture_output=True, text=True, timeout=300,
                         cwd=tmp_path, env=env)
    assert out.returncode == 0, out.stdout + out.stderr
    report = json.loads(out.stdout.strip().splitlines()[-1])
    origin = [m for m in report["messages"] if m.startswith("LdvmAero: instance")]
    assert origin and "/resources/ldvm_cosim/__init__.py" in origin[0]
    assert report["n_tev"] == 10
