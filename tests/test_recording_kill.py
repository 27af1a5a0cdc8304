"""A recording process killed with SIGKILL mid-run: ``recover`` gives a whole, indexed file.

The child process records a long run and reports each snapshot on stdout (after the recorder has
flushed it); the parent kills it with SIGKILL after the fifth report, while it is still stepping.
"""

from __future__ import annotations

import math
import os
import signal
import subprocess
import sys
import textwrap
from pathlib import Path

import numpy as np
import pytest
from mcap.reader import make_reader

from ldvm_cosim import AeroSolver, BodyState, SolverConfig
from ldvm_cosim.recording import IncompleteRecordingError, read_recording, recover

REPO = Path(__file__).resolve().parents[1]
K = 10
CHILD = textwrap.dedent(
    """
    import math, sys
    from ldvm_cosim import AeroSolver, BodyState, SolverConfig
    from ldvm_cosim.recording import Recorder

    class Report:
        def on_step(self, msg):
            pass
        def on_snapshot(self, msg):
            print("SNAP", msg.step, flush=True)

    def motion(t):
        w, a0, h0 = 2.0, math.radians(10.0), 0.25
        return BodyState(alpha=a0 * math.sin(w * t), alpha_dot=a0 * w * math.cos(w * t),
                         h=h0 * math.sin(w * t - math.pi / 2), h_dot=h0 * w * math.cos(w * t - math.pi / 2),
                         beta=0.1 * math.sin(w * t), beta_dot=0.2 * math.cos(w * t))

    config = SolverConfig(hinge=0.75, lesp_crit=0.11, pivot=1 / 3)
    rec = Recorder(AeroSolver(config), sys.argv[1], snapshot_every=%d, listeners=[Report()])
    print("READY", flush=True)
    for i in range(1, 100000):
        rec.step(motion(i * config.dt), config.dt)
    """
    % K
)


def motion(t: float) -> BodyState:
    w, a0, h0 = 2.0, math.radians(10.0), 0.25
    return BodyState(alpha=a0 * math.sin(w * t), alpha_dot=a0 * w * math.cos(w * t),
                     h=h0 * math.sin(w * t - math.pi / 2), h_dot=h0 * w * math.cos(w * t - math.pi / 2),
                     beta=0.1 * math.sin(w * t), beta_dot=0.2 * math.cos(w * t))


@pytest.mark.skipif(not hasattr(signal, "SIGKILL"), reason="needs SIGKILL")
def test_sigkill_mid_run_then_recover(tmp_path):
    src, dst = tmp_path / "killed.mcap", tmp_path / "recovered.mcap"
    env = dict(os.environ, PYTHONPATH=os.pathsep.join([str(REPO), os.environ.get("PYTHONPATH", "")]))
    child = subprocess.Popen([sys.executable, "-c", CHILD, str(src)], stdout=subprocess.PIPE, text=True,
                             env=env, cwd=tmp_path)
    reported = []
    try:
        for line in child.stdout:
            if line.startswith("SNAP"):
                reported.append(int(line.split()[1]))
                if len(reported) == 5:
                    break
        assert child.poll() is None, "the child ended before it was killed"
        os.kill(child.pid, signal.SIGKILL)
        child.wait(timeout=30)
    finally:
        if child.poll() is None:
            child.kill()
            child.wait()
    assert child.returncode == -signal.SIGKILL
    assert reported == [10, 20, 30, 40, 50]

    # The killed file has no footer: strict reading refuses it.
    with pytest.raises(IncompleteRecordingError):
        read_recording(src)

    report = recover(src, dst)
    assert not report.source_complete
    rec = read_recording(dst)
    assert rec.complete
    last = int(rec.snapshots.steps[-1])
    assert last >= 50 and last % K == 0
    # every step up to the last flushed snapshot, and no step after it
    assert rec.steps["step"].tolist() == list(range(1, last + 1))
    assert rec.snapshots.steps.tolist() == list(range(K, last + 1, K))
    assert rec.config == SolverConfig(hinge=0.75, lesp_crit=0.11, pivot=1 / 3)

    # The values are the solver's: rerun the same steps here and compare bit for bit.
    solver = AeroSolver(rec.config)
    cl = [solver.step(motion(i * rec.config.dt), rec.config.dt).cl for i in range(1, last + 1)]
    assert np.array_equal(np.asarray(cl).view(np.uint64), rec.steps["cl"].view(np.uint64))
    assert np.array_equal(rec.snapshots[-1].x, solver.wake.x)

    # The recovered file is indexed: mcap's seeking reader finds its summary and chunk indexes.
    with open(dst, "rb") as f:
        reader = make_reader(f)
        summary = reader.get_summary()
        assert summary is not None and summary.chunk_indexes
        n = sum(1 for _ in reader.iter_messages(topics=["/step"]))
    assert n == last
