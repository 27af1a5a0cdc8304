"""The same sweep on a local dask.distributed cluster (processes, one thread per worker)."""

import pytest

distributed = pytest.importorskip("distributed")

from ldvm_cosim.sweep import load_sweep, read_results, run_sweep  # noqa: E402

from test_sweep_runner import TINY  # noqa: E402


def test_dask_cluster_runs_the_sweep_like_the_local_runner(tmp_path):
    from dask.distributed import LocalCluster

    path = tmp_path / "tiny.toml"
    path.write_text(TINY)
    spec = load_sweep(path)
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster:
        rep = run_sweep(spec, tmp_path / "dask.csv", scheduler=cluster.scheduler_address, progress=False)
        assert (rep.ran, rep.failed) == (4, 0) and rep.runner.startswith("dask")
        again = run_sweep(spec, tmp_path / "dask.csv", scheduler=cluster.scheduler_address, progress=False)
        assert again.ran == 0 and again.skipped == 4
    local = run_sweep(spec, tmp_path / "local.csv", workers=2, progress=False)
    assert local.ran == 4
    d = read_results(tmp_path / "dask.csv").sort("key")
    loc = read_results(tmp_path / "local.csv").sort("key")
    assert d["key"].tolist() == loc["key"].tolist()
    assert set(d["threads"]) == {1.0}                    # one numba thread per task
    assert len(set(d["worker"])) == 2                    # two worker processes
    for col in ("ct", "cp", "eta"):                      # small wakes: bitwise the same runs
        assert d[col].tolist() == loc[col].tolist()


def test_unreachable_scheduler_is_a_clear_error(tmp_path):
    import dask

    path = tmp_path / "tiny.toml"
    path.write_text(TINY)
    with dask.config.set({"distributed.comm.timeouts.connect": "2s"}):
        with pytest.raises(ValueError, match=r"--scheduler 'tcp://127\.0\.0\.1:9': cannot reach the dask scheduler"):
            run_sweep(load_sweep(path), tmp_path / "x.csv", scheduler="tcp://127.0.0.1:9", progress=False)
