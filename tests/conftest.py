"""Fixtures shared by several test modules."""

import os
import sys

import pytest


@pytest.fixture(scope="session")
def fmu_folder(tmp_path_factory):
    """One folder for the FMUs the tests build, shared by pytest-xdist's workers.

    Under xdist each worker has its own base temporary folder inside the run's; its parent is the
    run's and is common to the workers, so each FMU is built (and its solver precompiled, about a
    minute) once per run instead of once per worker (:func:`ldvm_cosim.fmu.testing.built_fmu`
    locks the build)."""
    base = tmp_path_factory.getbasetemp()
    return (base.parent if os.environ.get("PYTEST_XDIST_WORKER") else base) / "fmus"


@pytest.fixture(autouse=True)
def _sys_path_restored():
    """Undo what a test adds to ``sys.path``.

    pythonfmu puts an FMU's ``resources/`` folder at the head of ``sys.path`` for every instance
    loaded in this process, and it stays there after the instance is freed. Processes this one
    spawns later (the sweep's workers, a dask cluster's) start from that ``sys.path`` and would
    import the FMU's bundled copy of ``ldvm_cosim`` from a test's extraction folder instead of the
    package under test, and compile it afresh there (about a minute per worker)."""
    saved = list(sys.path)
    yield
    sys.path[:] = saved


@pytest.fixture
def one_numba_thread():
    """Run the test's wake kernels on one thread: long coupled runs are much faster on one thread
    when the 2-core machine is shared. The previous thread count is restored afterwards."""
    import numba

    n = numba.get_num_threads()
    numba.set_num_threads(1)
    yield
    numba.set_num_threads(n)
