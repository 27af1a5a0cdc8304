"""Rerun sees the recording: protobuf fields as typed columns, and the replay's entities and rows."""

from __future__ import annotations

import argparse
import math
import shutil
import subprocess
import sys
from collections import Counter
from pathlib import Path

import numpy as np
import pytest

import rerun as rr
import pyarrow as pa
from rerun.chunk import McapReader, RrdReader  # noqa: E402

from ldvm_cosim import AeroSolver, BodyState, SolverConfig  # noqa: E402
from ldvm_cosim.commands import view  # noqa: E402
from ldvm_cosim.recording import Recorder, read_recording  # noqa: E402
from ldvm_cosim.recording.live import LiveViewer  # noqa: E402
from ldvm_cosim.recording.replay import replay  # noqa: E402
from ldvm_cosim.recording.scene import SERIES, vortex_colors  # noqa: E402

CONFIG = SolverConfig(hinge=0.75, lesp_crit=0.11, pivot=1 / 3)
N_STEPS, K = 60, 10
STEP_COL = "ldvm_cosim.v1.Step:message"
WAKE_COL = "ldvm_cosim.v1.WakeSnapshot:message"


def motion(t: float) -> BodyState:
    w, a0, h0, b0 = 2.0, math.radians(10.0), 0.25, math.radians(8.0)
    return BodyState(alpha=a0 * math.sin(w * t), alpha_dot=a0 * w * math.cos(w * t),
                     h=h0 * math.sin(w * t - math.pi / 2), h_dot=h0 * w * math.cos(w * t - math.pi / 2),
                     beta=b0 * math.sin(w * t), beta_dot=b0 * w * math.cos(w * t))


def run_case(path, listeners=()):
    with Recorder(AeroSolver(CONFIG), path, snapshot_every=K, listeners=listeners) as rec:
        for i in range(1, N_STEPS + 1):
            rec.step(motion(i * CONFIG.dt), CONFIG.dt)
    return path


@pytest.fixture(scope="module")
def mcap_path(tmp_path_factory):
    return run_case(tmp_path_factory.mktemp("rr") / "run.mcap")


def message_rows(chunks, entity: str, column: str) -> pa.StructArray:
    """All rows of ``column`` on ``entity`` (non-static chunks), in log-time order, as one struct array."""
    parts = []
    for ch in chunks:
        if ch.entity_path != entity or ch.is_static:
            continue
        rb = ch.to_record_batch()
        t = rb.column("message_log_time").cast(pa.int64()).to_numpy()
        parts.append((t, rb.column(column).flatten()))
    order = np.argsort(np.concatenate([t for t, _ in parts]), kind="stable")
    return pa.concat_arrays([a for _, a in parts]).take(pa.array(order))


def check_step_columns(rows: pa.StructArray, rec) -> None:
    typ = rows.type
    assert typ.field("cl").type == pa.float64() and typ.field("lesp").type == pa.float64()
    assert typ.field("step").type == pa.uint64() and typ.field("n_lev").type == pa.uint32()
    assert typ.field("lev_shed").type == pa.bool_()
    assert len(rows) == N_STEPS
    for name in ("t", "alpha", "h", "beta", "cl", "cd", "cm", "ch", "lesp", "gamma_bound"):
        got = rows.field(name).to_numpy()
        assert np.array_equal(got.view(np.uint64), rec.steps[name].view(np.uint64)), name
    assert rows.field("step").to_numpy().tolist() == rec.steps["step"].tolist()


def test_mcap_reader_decodes_the_step_fields_as_typed_columns(mcap_path):
    rec = read_recording(mcap_path)
    chunks = list(McapReader(mcap_path, timeline_type="duration_ns", decoders=["protobuf"]).stream())
    check_step_columns(message_rows(chunks, "/step", STEP_COL), rec)
    wake = message_rows(chunks, "/wake", WAKE_COL)
    assert len(wake) == N_STEPS // K
    assert wake.type.field("x").type == pa.list_(pa.field("item", pa.float64(), nullable=False))
    last = wake[len(wake) - 1].as_py()
    assert np.array_equal(last["x"], rec.snapshots[-1].x)


def test_rerun_mcap_convert_cli(mcap_path, tmp_path):
    exe = shutil.which("rerun", path=str(Path(sys.executable).parent)) or shutil.which("rerun")
    assert exe is not None, "rerun-sdk's rerun executable is missing"
    out = tmp_path / "converted.rrd"
    subprocess.run([exe, "mcap", "convert", str(mcap_path), "-o", str(out), "--timeline-type", "duration"],
                   check=True, capture_output=True, timeout=120)
    check_step_columns(message_rows(list(RrdReader(out).stream()), "/step", STEP_COL), read_recording(mcap_path))


def row_counts(rrd: Path) -> Counter:
    counts = Counter()
    for ch in RrdReader(rrd).stream():
        if not ch.is_static:
            counts[ch.entity_path] += ch.num_rows
    return counts


def check_replay_counts(counts: Counter, n_steps: int, n_snaps: int) -> None:
    for path in SERIES:
        assert counts[f"/{path}"] == n_steps, path
    for path in ("/world/foil/camber", "/world/foil/flap", "/world/foil/hinge", "/world/wake/tev", "/world/wake/lev"):
        assert counts[path] == n_snaps, path


def test_replay_rrd_holds_the_entities_and_rows(mcap_path, tmp_path):
    out = tmp_path / "replay.rrd"
    summary = replay(mcap_path, save=out)
    assert (summary.steps, summary.snapshots) == (N_STEPS, N_STEPS // K)
    check_replay_counts(row_counts(out), N_STEPS, N_STEPS // K)
    reader = RrdReader(out)
    assert len(reader.recordings()) == 1 and len(reader.blueprints()) == 1
    static = {ch.entity_path for ch in reader.stream() if ch.is_static}
    assert {"/world", "/info", "/world/reference", "/plots/loads/cl"} <= static
    # the timelines of the replay
    tl = set()
    for ch in reader.stream():
        tl.update(ch.timeline_names)
    assert {"step", "time"} <= tl


def test_view_command_saves_an_rrd(mcap_path, tmp_path, capsys):
    parser = argparse.ArgumentParser()
    view.register(parser.add_subparsers())
    out = tmp_path / "view.rrd"
    args = parser.parse_args(["view", str(mcap_path), "--save", str(out)])
    assert args.func(args) == 0
    assert "60 steps" in capsys.readouterr().out
    check_replay_counts(row_counts(out), N_STEPS, N_STEPS // K)
    with pytest.raises(FileNotFoundError):
        args.func(parser.parse_args(["view", str(tmp_path / "missing.mcap")]))


def test_live_viewer_streams_the_same_entities(tmp_path):
    out = tmp_path / "live.rrd"
    stream = rr.RecordingStream("ldvm_cosim_test")
    stream.save(str(out))
    run_case(tmp_path / "live.mcap", listeners=[LiveViewer(CONFIG, stream=stream)])
    stream.disconnect()
    check_replay_counts(row_counts(out), N_STEPS, N_STEPS // K)


def test_vortex_colours_tell_sign_and_strength():
    c = vortex_colors(np.array([1.0, -1.0, 0.0, 0.25]), 0, 1.0)
    assert c[0, 0] > c[0, 2] and c[1, 2] > c[1, 0]      # positive red, negative blue
    assert c[2, 0] == c[2, 1] == c[2, 2]                  # zero strength: grey
    assert abs(int(c[3, 0]) - int(c[3, 2])) < abs(int(c[0, 0]) - int(c[0, 2]))  # weaker: less saturated
    lev = vortex_colors(np.array([1.0]), 1, 1.0)
    assert not np.array_equal(lev[0], c[0])                # LEVs have their own colours


def test_replay_of_a_rigid_foil_without_lev_shedding(tmp_path):
    path = tmp_path / "rigid.mcap"
    with Recorder(AeroSolver(SolverConfig()), path, snapshot_every=5) as rec:
        for i in range(1, 13):
            rec.step(BodyState(alpha=0.05, h=0.01 * i), 0.015)
    out = tmp_path / "rigid.rrd"
    summary = replay(path, save=out)
    assert summary.snapshots == 3  # steps 5, 10 and the final 12
    assert "/world/foil/flap" not in summary.entities and "/plots/lesp/crit_pos" not in summary.entities
    counts = row_counts(out)
    assert counts["/world/foil/camber"] == 3 and counts["/world/foil/flap"] == 0
    assert counts["/plots/loads/cl"] == 12 and counts["/plots/lesp/crit_pos"] == 0
    assert read_recording(path).snapshots[0].hinge is None


def test_replay_of_a_gust_run_shows_the_gust_field_and_series(tmp_path):
    """A run in a 1 - cos gust: the replay logs the gust profile, its arrows and the chord's arrows at
    every snapshot, the per-step gust as a series, and a blueprint with the gust plot."""
    from ldvm_cosim.atmosphere import OneMinusCosine

    gust = OneMinusCosine(0.2, length=1.0, start=0.1)
    path = tmp_path / "gust.mcap"
    with Recorder(AeroSolver(SolverConfig(lesp_crit=0.15)), path, snapshot_every=10) as rec:
        for i in range(1, 41):
            rec.step(BodyState(alpha=0.05), 0.015, gust=gust(i * 0.015))
    out = tmp_path / "gust.rrd"
    summary = replay(path, save=out)
    assert {"/world/gust/profile", "/world/gust/arrows", "/world/gust/chord", "/plots/gust/w"} <= set(summary.entities)
    counts = row_counts(out)
    assert counts["/plots/gust/w"] == 40
    for entity in ("/world/gust/profile", "/world/gust/arrows", "/world/gust/chord"):
        assert counts[entity] == 4, entity
    # a recording from before gusts: no gust entity, no failure
    old = Path(__file__).resolve().parent / "data" / "pre_gust_recording.mcap"
    summary = replay(old, save=tmp_path / "old.rrd")
    assert not any("gust" in e for e in summary.entities)
