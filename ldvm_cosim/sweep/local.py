"""Run sweep points in local worker processes (the default runner).

Workers are *spawned* (not forked: numba's thread pools and forked children do not mix) with
``NUMBA_NUM_THREADS=1`` and one BLAS/OpenMP thread in their environment, so that N workers use N
cores: two numba-parallel runs on two cores slow each other many times over. Results come back as they finish
(``on_result(row)``), in any order. ``LDVM_COSIM_SWEEP_NICE=N`` in the environment lowers the
workers' priority by N (a shared machine). SIGTERM ends the workers with the sweep; a run cut off is
not recorded and runs again on the next resume.
"""

from __future__ import annotations

import contextlib
import multiprocessing
import os
from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait

from .evaluate import evaluate_point

__all__ = ["run_local", "available_cores", "ONE_THREAD_ENV"]

ONE_THREAD_ENV = {"NUMBA_NUM_THREADS": "1", "OMP_NUM_THREADS": "1", "OPENBLAS_NUM_THREADS": "1",
                  "MKL_NUM_THREADS": "1"}


def available_cores() -> int:
    """Cores this process may run on.

    Returns
    -------
    int
        The size of the CPU affinity set (``os.cpu_count()`` where that is not available).
    """
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:  # pragma: no cover - not Linux
        return os.cpu_count() or 1


@contextlib.contextmanager
def _environment(values: dict):
    """Set the environment variables ``values`` for the duration of the block, then restore them."""
    old = {k: os.environ.get(k) for k in values}
    os.environ.update(values)
    try:
        yield
    finally:
        for k, v in old.items():
            if v is None:
                os.environ.pop(k, None)
            else:
                os.environ[k] = v


def _init_worker() -> None:
    """Worker start-up: one numba/BLAS/OpenMP thread and, with ``LDVM_COSIM_SWEEP_NICE``, a lower priority."""
    os.environ.update(ONE_THREAD_ENV)
    try:  # lower priority: the machine is shared
        os.nice(int(os.environ.get("LDVM_COSIM_SWEEP_NICE", "0")))
    except OSError:  # pragma: no cover
        pass


def run_local(cases: list[dict], on_result, workers: int | None = None) -> None:
    """Evaluate ``cases`` (resolved case dicts) in ``workers`` processes (default: all cores).

    The workers are spawned with :data:`ONE_THREAD_ENV` (the children inherit the environment of the
    moment they start). On any exception (SIGTERM included) the workers are ended and the runs in
    progress are lost, not recorded.

    Parameters
    ----------
    cases : list of dict
        The points' resolved cases.
    on_result : callable
        Called with each results row as it finishes, in any order.
    workers : int, optional
        Worker processes (at most one per case); every available core by default.

    Raises
    ------
    ValueError
        If ``workers`` < 1.
    """
    if not cases:
        return
    workers = available_cores() if workers is None else int(workers)
    if workers < 1:
        raise ValueError(f"workers = {workers}: must be >= 1")
    workers = min(workers, len(cases))
    ctx = multiprocessing.get_context("spawn")
    # the spawned children inherit the environment of the moment they start
    with _environment(ONE_THREAD_ENV):
        pool = ProcessPoolExecutor(workers, mp_context=ctx, initializer=_init_worker)
    try:
        with _terminate_as_exit():
            _drive(pool, cases, on_result, workers)
    except BaseException:
        _stop(pool)
        raise
    pool.shutdown(wait=True)


def _drive(pool, cases, on_result, workers) -> None:
    # keep a bounded number in flight, so that an interrupt does not leave hundreds queued
    """Submit the cases keeping at most 2 × ``workers`` in flight (an interrupt leaves few queued) and pass on each result."""
    queue = iter(cases)
    pending = set()
    for case in queue:
        pending.add(pool.submit(evaluate_point, case))
        if len(pending) >= 2 * workers:
            break
    while pending:
        done, pending = wait(pending, return_when=FIRST_COMPLETED)
        for fut in done:
            on_result(fut.result())
            nxt = next(queue, None)
            if nxt is not None:
                pending.add(pool.submit(evaluate_point, nxt))


def _stop(pool) -> None:
    """Cancel what is queued and end the workers now (a run in progress is lost, not recorded)."""
    procs = list(getattr(pool, "_processes", {}).values())
    pool.shutdown(wait=False, cancel_futures=True)
    for proc in procs:
        if proc.is_alive():
            proc.terminate()
    for proc in procs:
        proc.join(timeout=5)


@contextlib.contextmanager
def _terminate_as_exit():
    """SIGTERM raises SystemExit in the main thread, so that the workers are ended with the sweep."""
    import signal
    import threading

    if threading.current_thread() is not threading.main_thread():
        yield
        return

    def handler(signum, frame):
        """Raise SystemExit(128 + signum)."""
        raise SystemExit(128 + signum)

    old = signal.signal(signal.SIGTERM, handler)
    try:
        yield
    finally:
        signal.signal(signal.SIGTERM, old)
