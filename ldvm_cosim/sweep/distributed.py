"""Run sweep points on a dask.distributed cluster (``--scheduler tcp://host:8786``).

Each point is one task, ``evaluate_point(case)``, which needs ``ldvm_cosim`` installed on the
workers and keeps numba to one thread inside the task. Start the workers with one thread each, e.g.
``dask worker tcp://host:8786 --nworkers 8 --nthreads 1`` (the numba kernels of two tasks in one
worker process would otherwise share its cores). ``scheduler="local"`` starts a
:class:`dask.distributed.LocalCluster` of ``workers`` processes with one thread each.

The task keys are the points' hashes, so resubmitting a point that the cluster still holds reuses it.
"""

from __future__ import annotations

import contextlib

from .evaluate import evaluate_point
from .local import ONE_THREAD_ENV, available_cores

__all__ = ["run_dask", "local_cluster"]


def _require_distributed():
    """Check that dask.distributed can be imported.

    Raises
    ------
    ValueError
        If it cannot, with the install hint.
    """
    try:
        import distributed  # noqa: F401
    except ImportError:
        raise ValueError("--scheduler needs dask.distributed: pip install 'dask[distributed]' "
                         "(or ldvm-cosim[dask])") from None


def local_cluster(workers: int | None = None):
    """A LocalCluster of ``workers`` processes (default: all cores), one thread each.

    Parameters
    ----------
    workers : int, optional
        The number of worker processes; every available core by default.

    Returns
    -------
    dask.distributed.LocalCluster
        The cluster (no dashboard; the workers' environment keeps numba and BLAS to one thread).

    Raises
    ------
    ValueError
        If dask.distributed is not installed.
    """
    _require_distributed()
    from dask.distributed import LocalCluster

    n = available_cores() if workers is None else int(workers)
    return LocalCluster(n_workers=n, threads_per_worker=1, processes=True, dashboard_address=None,
                        env=dict(ONE_THREAD_ENV))


def run_dask(cases: list[dict], keys: list[str], on_result, scheduler: str, workers: int | None = None) -> None:
    """Evaluate ``cases`` on the cluster at ``scheduler`` (an address, or "local").

    Each case is one task keyed by its point's hash; results are passed to ``on_result`` as they
    complete. If anything goes wrong (or the caller is interrupted), the outstanding tasks are
    cancelled. The connect timeout is dask's own setting (``distributed.comm.timeouts.connect``).

    Parameters
    ----------
    cases : list of dict
        The points' resolved cases.
    keys : list of str
        Their hashes (:func:`ldvm_cosim.sweep.spec.case_key`).
    on_result : callable
        Called with each results row.
    scheduler : str
        The scheduler's address (``tcp://host:8786``) or "local" for a :func:`local_cluster`.
    workers : int, optional
        Processes of the local cluster.

    Raises
    ------
    ValueError
        If dask.distributed is not installed or the scheduler cannot be reached.
    """
    _require_distributed()
    from dask.distributed import Client, as_completed

    if not cases:
        return
    with contextlib.ExitStack() as stack:
        if scheduler == "local":
            cluster = stack.enter_context(local_cluster(workers))
            client = stack.enter_context(Client(cluster))
        else:
            import dask

            # the connect timeout is dask's own setting (distributed.comm.timeouts.connect, 30 s)
            timeout = dask.config.get("distributed.comm.timeouts.connect")
            try:
                client = stack.enter_context(Client(scheduler, timeout=timeout))
            except (OSError, TimeoutError) as exc:
                raise ValueError(f"--scheduler {scheduler!r}: cannot reach the dask scheduler ({exc})") from None
        futures = [client.submit(evaluate_point, case, key=f"ldvm-point-{key}", pure=False)
                   for case, key in zip(cases, keys)]
        try:
            for fut in as_completed(futures):
                on_result(fut.result())
                fut.release()
        except BaseException:
            client.cancel(futures)
            raise
