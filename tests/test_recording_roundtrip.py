"""Recorder → MCAP → read_recording: every value comes back bit for bit; same run, same bytes."""

from __future__ import annotations

import math

import numpy as np
import pytest

from ldvm_cosim import AeroSolver, BodyState, Loads, SolverConfig, __version__
from ldvm_cosim.recording import IncompleteRecordingError, Recorder, read_recording, recover
from ldvm_cosim.recording import schema
from ldvm_cosim.aero.wake import LEV, TEV

CONFIG = SolverConfig(hinge=0.75, lesp_crit=0.11, pivot=1 / 3)
N_STEPS = 200
K = 10


def motion(t: float) -> BodyState:
    """Pitch 10 deg, heave 0.25c (lagging by 90 deg), flap 8 deg, at omega = 2 U/c: sheds LEVs early."""
    w = 2.0
    a0, h0, b0 = math.radians(10.0), 0.25, math.radians(8.0)
    return BodyState(alpha=a0 * math.sin(w * t), alpha_dot=a0 * w * math.cos(w * t),
                     h=h0 * math.sin(w * t - math.pi / 2), h_dot=h0 * w * math.cos(w * t - math.pi / 2),
                     beta=b0 * math.sin(w * t), beta_dot=b0 * w * math.cos(w * t))


def bits(a) -> np.ndarray:
    return np.ascontiguousarray(np.asarray(a, dtype=np.float64)).view(np.uint64)


def record_run(path, case_file=None):
    """Run the case through a Recorder; return the solver's loads, states and snapshot truths."""
    solver = AeroSolver(CONFIG)
    loads, states, truth = [], [], {}
    # flush_seconds=None: chunk boundaries from the step count only, so two runs give the same bytes
    with Recorder(solver, path, snapshot_every=K, case_file=case_file, metadata={"case": "test"},
                  flush_seconds=None) as rec:
        assert rec.solver is solver
        for i in range(1, N_STEPS + 1):
            state = motion(i * CONFIG.dt)
            loads.append(rec.step(state, CONFIG.dt))
            states.append(state)
            if solver.step_count % K == 0:
                w = solver.wake
                cx, cz = solver.camber_line()
                truth[solver.step_count] = dict(
                    t=solver.time, x=w.x.copy(), z=w.z.copy(), gamma=w.gamma.copy(), kind=w.kind.copy(),
                    age=solver.time - w.birth, birth=w.birth.copy(), cx=cx.copy(), cz=cz.copy(),
                    hinge=solver.hinge_point())
    return loads, states, truth


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    d = tmp_path_factory.mktemp("rec")
    case = d / "case.toml"
    case.write_text('[solver]\nhinge = 0.75\nlesp_crit = 0.11\n')
    path = d / "run.mcap"
    loads, states, truth = record_run(path, case_file=case)
    return path, loads, states, truth, case


def test_case_sheds_levs_and_has_a_flap(run):
    _, loads, _, truth, _ = run
    assert max(L.n_lev for L in loads) > 0
    assert all(t["hinge"] is not None for t in truth.values())


def test_steps_round_trip_bit_for_bit(run):
    path, loads, states, _, _ = run
    rec = read_recording(path)
    st = rec.steps
    assert rec.complete and st.n_rows == N_STEPS
    assert np.array_equal(st["step"], [L.step for L in loads])
    assert np.array_equal(bits(st["t"]), bits([L.time for L in loads]))
    assert np.array_equal(bits(st.time), bits(st.t))
    for name in ("alpha", "alpha_dot", "h", "h_dot", "beta", "beta_dot"):
        assert np.array_equal(bits(st[name]), bits([getattr(s, name) for s in states])), name
    for name in Loads.field_names():
        if name in ("time", "step"):
            continue
        got = st[name]
        want = [getattr(L, name) for L in loads]
        if got.dtype == np.float64:
            assert np.array_equal(bits(got), bits(want)), name
        else:
            assert np.array_equal(got, np.asarray(want, dtype=got.dtype)), name
    assert np.all(st["u"] == CONFIG.u_ref) and np.all(st["u_is_reference"])
    assert np.all(st["dt"] == CONFIG.dt)
    assert st["n_tev"].dtype == np.int64 and st["lev_shed"].dtype == bool
    assert st.row(0)["step"] == 1 and st.index_of_step(N_STEPS) == N_STEPS - 1
    assert st.to_structured()["cl"][5] == st.cl[5]


def test_snapshots_round_trip_bit_for_bit(run):
    path, _, _, truth, _ = run
    rec = read_recording(path)
    assert rec.snapshots.steps.tolist() == list(range(K, N_STEPS + 1, K))
    for step, want in truth.items():
        s = rec.snapshots.at_step(step)
        assert s.step == step and bits(s.t) == bits(want["t"])
        for name in ("x", "z", "gamma", "age", "birth"):
            assert np.array_equal(bits(getattr(s, name)), bits(want[name])), name
        assert np.array_equal(s.kind, want["kind"]) and s.kind.dtype == np.int8
        assert np.array_equal(bits(s.camber_x), bits(want["cx"]))
        assert np.array_equal(bits(s.camber_z), bits(want["cz"]))
        assert s.hinge == want["hinge"]
        # the flap line starts at the hinge and ends at the trailing edge
        assert (s.flap_x[0], s.flap_z[0]) == want["hinge"]
        assert s.flap_x[-1] == want["cx"][-1] and s.flap_z[-1] == want["cz"][-1]
    last = rec.snapshots[-1]
    assert np.count_nonzero(last.kind == LEV) > 0 and np.count_nonzero(last.kind == TEV) > 0
    assert np.array_equal(last.is_lev, last.kind == 1)


def test_snapshot_lookup_by_time(run):
    path, *_ = run
    rec = read_recording(path)
    s = rec.snapshots.at_step(50)
    assert rec.snapshots.at_time(s.t) is s
    assert rec.snapshots.at_time(s.t + 0.5 * K * CONFIG.dt) is s      # latest at or before
    assert rec.snapshot(t=s.t) is s and rec.snapshot(step=50) is s
    with pytest.raises(KeyError):
        rec.snapshots.at_step(55)
    with pytest.raises(KeyError):
        rec.snapshots.at_time(0.0)


def test_config_metadata_and_case_file(run):
    path, _, _, _, case = run
    rec = read_recording(path)
    assert rec.config == CONFIG
    assert rec.version == __version__
    assert rec.metadata["ldvm_cosim"]["snapshot_every"] == str(K)
    assert rec.metadata["config"]["hinge"] == "0.75"
    assert rec.metadata["run"] == {"case": "test"}
    assert rec.case_file == ("case.toml", case.read_bytes())


def test_same_run_twice_gives_identical_bytes(run, tmp_path):
    path, _, _, _, case = run
    again = tmp_path / "again.mcap"
    record_run(again, case_file=case)
    assert again.read_bytes() == path.read_bytes()


def test_refused_step_writes_nothing(tmp_path):
    solver = AeroSolver(CONFIG)
    path = tmp_path / "bad.mcap"
    with Recorder(solver, path, snapshot_every=5, case_file=("case.toml", "x = 1\n")) as rec:
        for i in range(1, 8):
            rec.step(motion(i * CONFIG.dt), CONFIG.dt)
        for bad in (BodyState(alpha=float("nan")), BodyState(alpha=2.0)):
            with pytest.raises(ValueError):
                rec.step(bad, CONFIG.dt)
        with pytest.raises(ValueError):
            rec.step(motion(8 * CONFIG.dt), -1.0)
        assert rec.n_steps == 7 and solver.step_count == 7
        rec.step(motion(8 * CONFIG.dt), CONFIG.dt)
    out = read_recording(path)
    assert out.case_file == ("case.toml", b"x = 1\n")
    assert out.steps["step"].tolist() == list(range(1, 9))
    assert out.snapshots.steps.tolist() == [5, 8]  # every 5, plus the final state


def test_exception_inside_with_still_finishes_the_file(tmp_path):
    path = tmp_path / "exc.mcap"
    with pytest.raises(RuntimeError):
        with Recorder(AeroSolver(CONFIG), path, snapshot_every=0) as rec:
            for i in range(1, 4):
                rec.step(motion(i * CONFIG.dt), CONFIG.dt)
            raise RuntimeError("boom")
    out = read_recording(path)
    assert out.complete and out.steps.n_rows == 3 and out.snapshots.steps.tolist() == [3]
    with pytest.raises(RuntimeError):
        rec.step(motion(1.0), CONFIG.dt)  # closed


def test_on_demand_snapshot_and_substeps(tmp_path):
    solver = AeroSolver(CONFIG)
    path = tmp_path / "sub.mcap"
    with Recorder(solver, path, snapshot_every=4, final_snapshot=False) as rec:
        rec.step(motion(3 * CONFIG.dt), 3 * CONFIG.dt)   # 3 sub-steps
        assert rec.snapshot() == 3 and rec.snapshot() == 3  # no duplicate
        rec.step(motion(6 * CONFIG.dt), 3 * CONFIG.dt)   # passes step 4: snapshot at 6
        rec.step(BodyState(u=1.25), CONFIG.dt)
    out = read_recording(path)
    assert out.steps["step"].tolist() == [3, 6, 7]
    assert out.snapshots.steps.tolist() == [3, 6]
    assert out.steps["u"].tolist() == [1.0, 1.0, 1.25]
    assert out.steps["u_is_reference"].tolist() == [True, True, False]


def test_recover_of_a_complete_file_keeps_everything(run, tmp_path):
    path, *_ = run
    dst = tmp_path / "copy.mcap"
    report = recover(path, dst)
    assert report.source_complete and report.messages_per_topic == {"/step": N_STEPS, "/wake": N_STEPS // K}
    a, b = read_recording(path), read_recording(dst)
    assert all(np.array_equal(a.steps[k], b.steps[k]) for k in a.steps)
    assert b.metadata == a.metadata and b.attachments == a.attachments


def test_truncated_file_is_refused_when_strict(run, tmp_path):
    path, *_ = run
    cut = tmp_path / "cut.mcap"
    cut.write_bytes(path.read_bytes()[: path.stat().st_size // 2])
    with pytest.raises(IncompleteRecordingError):
        read_recording(cut)
    part = read_recording(cut, strict=False)
    assert not part.complete and 0 < part.steps.n_rows < N_STEPS


def test_schema_covers_the_step_interface_and_proto_file_is_current():
    step_fields = {name for name, *_ in schema.STEP_FIELDS}
    assert set(Loads.field_names()) - {"time"} <= step_fields
    assert {"alpha", "alpha_dot", "h", "h_dot", "beta", "beta_dot", "u", "t", "step"} <= step_fields
    for table in (schema.STEP_FIELDS, schema.WAKE_FIELDS):
        numbers = [n for _, n, *_ in table]
        assert len(set(numbers)) == len(numbers)
    assert schema.PROTO_PATH.read_text(encoding="utf-8") == schema.render_proto()


def test_committed_sample_recording_is_readable():
    from pathlib import Path

    sample = Path(__file__).resolve().parents[1] / "recordings" / "sample.mcap"
    assert sample.exists(), "recordings/sample.mcap is part of the repository"
    assert sample.stat().st_size < 2 * 1024 * 1024
    rec = read_recording(sample)
    assert rec.complete and rec.steps.n_rows > 100 and len(rec.snapshots) > 10
    assert rec.config.hinge == 0.75 and rec.config.lesp_crit == 0.11
    assert rec.steps["n_lev"].max() > 0


def test_committed_sample_recording_is_what_the_current_solver_records(tmp_path):
    """recordings/sample.mcap is remade by ``python -m ldvm_cosim.recording.sample``: its configuration,
    metadata, every step and every wake snapshot must be what the installed code records now (a solver
    change that alters a bit of the sample case fails here: remake the sample with that command)."""
    from pathlib import Path

    from ldvm_cosim.recording.sample import make_sample

    committed = read_recording(Path(__file__).resolve().parents[1] / "recordings" / "sample.mcap")
    fresh = read_recording(make_sample(tmp_path / "sample.mcap"))
    assert committed.config == fresh.config
    assert committed.metadata == fresh.metadata
    assert sorted(committed.steps) == sorted(fresh.steps)
    for name in fresh.steps:
        np.testing.assert_array_equal(committed.steps[name], fresh.steps[name], err_msg=f"step column {name}")
    assert len(committed.snapshots) == len(fresh.snapshots)
    for a, b in zip(committed.snapshots, fresh.snapshots):
        assert (a.step, a.t, a.hinge) == (b.step, b.t, b.hinge)
        for f in ("x", "z", "gamma", "kind", "age", "birth", "camber_x", "camber_z", "flap_x", "flap_z"):
            np.testing.assert_array_equal(getattr(a, f), getattr(b, f), err_msg=f"snapshot {a.step} {f}")


def test_snapshots_carry_the_gust_field_bit_for_bit(tmp_path):
    """A gust run's snapshots hold the solver's gust history (points, values, the input upstream of
    them); the reader's ``gust_at`` is the field the solver used; a still-air snapshot carries none."""
    from ldvm_cosim.atmosphere import OneMinusCosine

    cfg = SolverConfig(lesp_crit=0.15, dt=0.015)
    gust = OneMinusCosine(0.2, length=1.0, start=0.1)
    path = tmp_path / "gust.mcap"
    fields = []
    with Recorder(AeroSolver(cfg), path, snapshot_every=0) as rec:
        for k in range(1, 61):
            rec.step(BodyState(alpha=0.05), cfg.dt, gust=gust(k * cfg.dt))
            if k in (20, 40):
                rec.snapshot()
                fields.append((rec.solver.gust_history.field(), rec.solver.gust_history))
    snaps = read_recording(path).snapshots
    assert len(snaps) == 3  # steps 20, 40 and the final one
    for snap, ((gx, gw, _, w_up), history) in zip(snaps, fields):
        assert snap.gust_x.size > 10
        np.testing.assert_array_equal(snap.gust_x, gx)
        np.testing.assert_array_equal(snap.gust_w, gw)
        assert snap.gust_upstream == w_up
        x = np.linspace(gx[0] - 0.5, gx[-1] + 0.5, 301)
        np.testing.assert_array_equal(snap.gust_at(x), history.velocity_at(x))
    assert snaps[1].gust_w.max() > 0.05
    still = tmp_path / "still.mcap"
    with Recorder(AeroSolver(cfg), still, snapshot_every=5) as rec:
        for k in range(1, 11):
            rec.step(BodyState(alpha=0.05), cfg.dt)
    for snap in read_recording(still).snapshots:
        assert snap.gust_x.size == 0 and snap.gust_upstream == 0.0
        assert np.array_equal(snap.gust_at(np.array([0.0, 1.0])), np.zeros(2))


def test_recordings_from_before_gust_snapshots_still_read():
    """The committed sample (written before snapshots carried the gust: its own schema has no gust
    field) and the recording from before gusts existed read, with empty gust fields."""
    from pathlib import Path

    root = Path(__file__).resolve().parents[1]
    for path in (root / "recordings" / "sample.mcap", root / "tests" / "data" / "pre_gust_recording.mcap"):
        rec = read_recording(path)
        assert rec.complete and len(rec.snapshots) > 0
        for snap in rec.snapshots:
            assert snap.gust_x.size == 0 and snap.gust_w.size == 0 and snap.gust_upstream == 0.0
