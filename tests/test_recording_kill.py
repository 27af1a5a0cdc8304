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
# The children's motion and configuration (both kill tests).
CHILD_MOTION = textwrap.dedent(
    """
    def motion(t):
        w, a0, h0 = 2.0, math.radians(10.0), 0.25
        return BodyState(alpha=a0 * math.sin(w * t), alpha_dot=a0 * w * math.cos(w * t),
                         h=h0 * math.sin(w * t - math.pi / 2), h_dot=h0 * w * math.cos(w * t - math.pi / 2),
                         beta=0.1 * math.sin(w * t), beta_dot=0.2 * math.cos(w * t))

    config = SolverConfig(hinge=0.75, lesp_crit=0.11, pivot=1 / 3)
    """
)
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

    __MOTION_AND_CONFIG__
    rec = Recorder(AeroSolver(config), sys.argv[1], snapshot_every=%d, listeners=[Report()])
    print("READY", flush=True)
    for i in range(1, 100000):
        rec.step(motion(i * config.dt), config.dt)
    """
    % K
).replace("__MOTION_AND_CONFIG__\n", CHILD_MOTION.lstrip("\n"))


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


# -- kills at random moments, including before the first snapshot and with snapshot_every=0 --------
# The child prints "STEP n" after each step, so that after the kill its stdout tells how far it got
# (n, or n + 1 if it died between the step and the print). Kill points come from a fixed seed.
RANDOM_CHILD = textwrap.dedent(
    """
    import math, sys, time
    from ldvm_cosim import AeroSolver, BodyState, SolverConfig
    from ldvm_cosim.recording import Recorder

    path, snapshot_every, flush_every, flush_seconds, pause = sys.argv[1:6]
    flush_seconds = None if flush_seconds == "none" else float(flush_seconds)

    __MOTION_AND_CONFIG__
    rec = Recorder(AeroSolver(config), path, snapshot_every=int(snapshot_every), flush_every=int(flush_every),
                   flush_seconds=flush_seconds)
    print("READY", flush=True)
    for i in range(1, 100000):
        rec.step(motion(i * config.dt), config.dt)
        print("STEP", i, repr(time.monotonic()), flush=True)
        if float(pause):
            time.sleep(float(pause))
    """
).replace("__MOTION_AND_CONFIG__\n", CHILD_MOTION.lstrip("\n"))
CONFIG = SolverConfig(hinge=0.75, lesp_crit=0.11, pivot=1 / 3)


def _run_and_kill(path, *, after_steps, snapshot_every, flush_every, flush_seconds=None, pause=0.0, delay=0.0):
    """Start the child, SIGKILL it ``delay`` s after it reported ``after_steps`` steps (0: right after
    the recorder opened); return ``[(step, monotonic time)]`` of every step it reported."""
    env = dict(os.environ, PYTHONPATH=os.pathsep.join([str(REPO), os.environ.get("PYTHONPATH", "")]),
               NUMBA_NUM_THREADS="1")
    args = [str(path), str(snapshot_every), str(flush_every), "none" if flush_seconds is None else str(flush_seconds),
            str(pause)]
    child = subprocess.Popen([sys.executable, "-c", RANDOM_CHILD, *args], stdout=subprocess.PIPE, text=True,
                             env=env, cwd=path.parent)
    steps = []
    try:
        for line in child.stdout:
            _parse_step(line, steps)
            if (line.startswith("READY") and after_steps == 0) or len(steps) >= after_steps > 0:
                break
        assert child.poll() is None, "the child ended before it was killed"
        if delay:
            import time

            time.sleep(delay)
        os.kill(child.pid, signal.SIGKILL)
        rest = child.stdout.read()  # what it printed before it died
        child.wait(timeout=30)
    finally:
        if child.poll() is None:
            child.kill()
            child.wait()
    assert child.returncode == -signal.SIGKILL
    for line in rest.splitlines(keepends=True):
        _parse_step(line, steps)
    return steps


def _parse_step(line, steps) -> None:
    """Append ``(n, t)`` of a whole ``STEP n t`` line (the kill may cut the last line short)."""
    parts = line.split()
    if line.endswith("\n") and len(parts) == 3 and parts[0] == "STEP":
        steps.append((int(parts[1]), float(parts[2])))


def _reference_bytes(path, n_steps, snapshot_every, flush_every) -> bytes:
    """The complete file of the same run, ``n_steps`` long (no wall-clock flush: same chunks)."""
    from ldvm_cosim.recording import Recorder

    with Recorder(AeroSolver(CONFIG), path, snapshot_every=snapshot_every, flush_every=flush_every,
                  flush_seconds=None) as rec:
        for i in range(1, n_steps + 1):
            rec.step(motion(i * CONFIG.dt), CONFIG.dt)
    return path.read_bytes()


def _kill_cases():
    """(snapshot_every, kill after this many steps) from a fixed seed: at the open, before the first
    flush, before the first snapshot, and mid-run with and without snapshots."""
    import random

    rng = random.Random(20261217)
    return [(0, 0), (0, rng.randint(1, 99)), (0, rng.randint(150, 350)), (10, rng.randint(1, 9)),
            (50, rng.randint(1, 49)), (50, rng.randint(120, 300))]


@pytest.mark.skipif(not hasattr(signal, "SIGKILL"), reason="needs SIGKILL")
@pytest.mark.parametrize("snapshot_every, after_steps", _kill_cases())
def test_sigkill_at_random_moment_loses_at_most_one_chunk(tmp_path, snapshot_every, after_steps):
    """Whenever the kill lands, the file is a byte prefix of the complete run's file, ``recover``
    reads it, and at most ``FLUSH_EVERY`` steps are lost, snapshots or not."""
    import random

    from ldvm_cosim.recording.writer import FLUSH_EVERY

    n = FLUSH_EVERY
    src, dst = tmp_path / "killed.mcap", tmp_path / "recovered.mcap"
    delay = random.Random(after_steps).uniform(0.0, 0.02)  # lands anywhere in the next steps
    # 2 ms between steps: the child cannot run far ahead of the kill point through the pipe's buffer
    steps = _run_and_kill(src, after_steps=after_steps, snapshot_every=snapshot_every, flush_every=n,
                          delay=delay, pause=0.002)
    done = steps[-1][0] if steps else 0  # it may have finished one more step without reporting it

    killed = src.read_bytes()
    assert len(killed) > 0, "nothing reached the disk"
    whole = _reference_bytes(tmp_path / "whole.mcap", done + 1, snapshot_every, n)
    assert whole.startswith(killed), "the killed file is not a prefix of the complete run's file"

    report = recover(src, dst)
    assert not report.source_complete
    assert report.metadata >= 2  # ldvm_cosim and config are there from the start
    rec = read_recording(dst)
    assert rec.config == CONFIG
    kept = rec.steps["step"].tolist()
    assert kept == list(range(1, len(kept) + 1))
    assert done + 1 - len(kept) <= n, f"lost {done + 1 - len(kept)} steps, more than one chunk ({n})"
    print(f"KILL snapshot_every={snapshot_every} reported={done} kept={len(kept)} "
          f"lost<={done + 1 - len(kept)} bytes={len(killed)}")
    if snapshot_every:
        assert rec.snapshots.steps.tolist() == [s for s in range(snapshot_every, len(kept) + 1, snapshot_every)]


@pytest.mark.skipif(not hasattr(signal, "SIGKILL"), reason="needs SIGKILL")
def test_sigkill_with_slow_steps_loses_at_most_flush_seconds(tmp_path):
    """No step bound, slow steps (a master that waits): the steps lost span less than ``flush_seconds``."""
    src, dst = tmp_path / "killed.mcap", tmp_path / "recovered.mcap"
    t_bound, pause = 0.4, 0.04
    steps = _run_and_kill(src, after_steps=23, snapshot_every=0, flush_every=0, flush_seconds=t_bound, pause=pause)
    recover(src, dst)
    kept = len(read_recording(dst).steps["step"])
    times = dict(steps)
    assert kept >= 1
    lost = [s for s, _ in steps if s > kept]
    print(f"KILL flush_seconds={t_bound} reported={steps[-1][0]} kept={kept} lost<={len(lost) + 1}")
    # the steps reported after the last flush were all taken within T of it (the margin covers the
    # child's delay between a step and its report on a loaded machine)
    if lost:
        assert times[lost[-1]] - times[kept] < t_bound + 0.2
    assert len(lost) <= t_bound / pause + 1
