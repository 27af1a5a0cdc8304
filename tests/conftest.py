"""Fixtures shared by several test modules."""

import pytest


@pytest.fixture
def one_numba_thread():
    """Run the test's wake kernels on one thread: long coupled runs are much faster on one thread
    when the 2-core machine is shared. The previous thread count is restored afterwards."""
    import numba

    n = numba.get_num_threads()
    numba.set_num_threads(1)
    yield
    numba.set_num_threads(n)
