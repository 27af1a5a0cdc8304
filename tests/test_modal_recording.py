"""Prescribed modal motion (case files, simulate), the history's and the recording's modal columns,
old recordings, and the replay of a run with modes."""

from __future__ import annotations

import math
from collections import Counter
from pathlib import Path

import numpy as np
import pytest

from ldvm_cosim import AeroSolver, SolverConfig
from ldvm_cosim.case import parse_case
from ldvm_cosim.modal_motion import ModalHarmonic, WithModes
from ldvm_cosim.motion import Harmonic
from ldvm_cosim.recording import Recorder, read_recording
from ldvm_cosim.simulate import simulate

ROOT = Path(__file__).resolve().parents[1]
MODES = [{"kind": "beam", "n": 1, "support": "clamped_le"}, {"kind": "chebyshev", "n": 2}]
CASE = """
[solver]
hinge = 0.75
modes = [{kind = "beam", n = 1, support = "clamped_le"}, {kind = "chebyshev", n = 2}]

[motion]
kind = "harmonic"
k = 1.0
h_amp = 0.1
beta_amp_deg = 3

[motion.modes]
amp = [0.05, 0.02]
phase_deg = [-90, 30]
mean = [0.0, 0.01]

[run]
n_steps = 12
"""


def test_case_with_modal_motion_runs_through_simulate_and_q_is_the_prescription():
    case = parse_case(CASE)
    assert case.config.n_modes == 2 and case.period == pytest.approx(math.pi)
    hist = simulate(case.config, case.motion, n_steps=case.n_steps)
    t = hist["t"]
    omega = 2.0  # k = 1, c = U = 1
    for j, (a, ph, m) in enumerate(((0.05, -90.0, 0.0), (0.02, 30.0, 0.01)), start=1):
        x = omega * t + math.radians(ph)
        np.testing.assert_allclose(hist[f"q_{j}"], m + a * np.cos(x), rtol=0, atol=1e-15)
        np.testing.assert_allclose(hist[f"q_dot_{j}"], -a * omega * np.sin(x), rtol=0, atol=1e-15)
    assert np.all(np.isfinite(hist["q_force_1"])) and np.any(hist["q_force_1"] != 0.0)
    # the history's C_Q is the solver's, step for step
    solver = AeroSolver(case.config)
    solver.reset(case.motion(0.0))
    qf = [solver.step(case.motion(k * case.config.dt), case.config.dt).q_force for k in range(1, 13)]
    np.testing.assert_array_equal(np.column_stack([hist["q_force_1"], hist["q_force_2"]]), np.array(qf))


def test_history_has_no_modal_columns_without_modes():
    hist = simulate(SolverConfig(), Harmonic(omega=2.0, h_amp=0.1), n_steps=3)
    assert not any(n.startswith("q_") for n in hist.names())


@pytest.mark.parametrize("modes_table, message", [
    ("amp = [0.05]", "amp = [0.05] has 1 value; [solver] modes has 2"),
    ("amp = [0.05, 0.02, 0.0]", "has 3 values; [solver] modes has 2"),
    ("amp = 0.05", "amp = 0.05: must be a list of 2 values"),
    ("amp = [0.05, 'x']", "amp[1] = 'x': not a real number"),
    ("amp = [0.05, nan]", "amp[1] = nan: must be finite"),
    ("amp = [0.05, 0.02]\nphase_deg = [0]", "phase_deg = [0] has 1 value"),
    ("amp = [0.05, 0.02]\nfreq = 1", "unknown keys ['freq']"),
    ("amp = [0.05, 0.02]\nk = 1\nomega = 2", "give k (reduced frequency) or omega, not both"),
    ("amp = [0.05, 0.02]\nk = -1", "k = -1: must be finite and > 0"),
    ("phase_deg = [0, 0]", "give amp = [...]"),
])
def test_bad_modal_motion_is_named(modes_table, message):
    text = CASE.replace("amp = [0.05, 0.02]\nphase_deg = [-90, 30]\nmean = [0.0, 0.01]", modes_table)
    with pytest.raises(ValueError, match="case \\[motion.modes\\]") as err:
        parse_case(text)
    assert message in str(err.value)


def test_modes_and_modal_motion_must_come_together():
    with pytest.raises(ValueError, match=r"the solver has 2 modes \(\[solver\] modes\); prescribe them"):
        parse_case(CASE.split("[motion.modes]")[0] + "[run]\nn_steps = 2\n")
    rigid = CASE.replace('modes = [{kind = "beam", n = 1, support = "clamped_le"}, {kind = "chebyshev", n = 2}]', "")
    with pytest.raises(ValueError, match=r"\[motion.modes\]: the solver has no modes"):
        parse_case(rigid)


def test_modal_motion_needs_a_frequency_and_shares_the_period():
    text = CASE.replace('kind = "harmonic"\nk = 1.0\nh_amp = 0.1\nbeta_amp_deg = 3', 'kind = "constant"\nalpha_deg = 2')
    with pytest.raises(ValueError, match=r"give k or omega: the motion \(Constant\) has no frequency"):
        parse_case(text)
    case = parse_case(text.replace("mean = [0.0, 0.01]", "mean = [0.0, 0.01]\nk = 0.5"))
    assert case.period == pytest.approx(2.0 * math.pi)  # a constant motion takes the modes' period
    other = CASE.replace("mean = [0.0, 0.01]", "mean = [0.0, 0.01]\nk = 0.5")
    assert parse_case(other).period is None  # two frequencies: not periodic, cycles refused
    with pytest.raises(ValueError, match="cycles needs a periodic motion"):
        parse_case(other.replace("n_steps = 12", "cycles = 2"))
    with pytest.raises(ValueError, match="ModalHarmonic.phase = \\[0.0\\]: has 1 values, amp has 2"):
        ModalHarmonic((0.1, 0.2), (0.0,), omega=1.0)


def record_modal_run(path, n=20, every=5):
    """A heaving, flapping foil with two prescribed modes, recorded; the solver's states and loads."""
    cfg = SolverConfig(hinge=0.75, modes=MODES, lesp_crit=0.2)
    motion = WithModes(Harmonic(omega=2.0, h_amp=0.1, beta_amp=0.05),
                       ModalHarmonic((0.05, 0.02), (0.0, 1.0), omega=2.0))
    solver = AeroSolver(cfg)
    solver.reset(motion(0.0))
    states, loads, camber = [], [], {}
    with Recorder(solver, path, snapshot_every=every, flush_seconds=None) as rec:
        for k in range(1, n + 1):
            s = motion(k * cfg.dt)
            loads.append(rec.step(s, cfg.dt))
            states.append(s)
            if k % every == 0:
                camber[k] = (solver.camber_line(), solver.hinge_point())
    return states, loads, camber


def test_recording_round_trips_the_modal_fields_bit_for_bit(tmp_path):
    path = tmp_path / "modes.mcap"
    states, loads, camber = record_modal_run(path)
    rec = read_recording(path)
    st = rec.steps
    assert st.n_modes == 2 and st.modal("q").shape == (20, 2)
    for j in range(2):
        np.testing.assert_array_equal(st[f"q_{j + 1}"], [s.q[j] for s in states])
        np.testing.assert_array_equal(st[f"q_dot_{j + 1}"], [s.q_dot[j] for s in states])
        np.testing.assert_array_equal(st[f"q_force_{j + 1}"], [L.q_force[j] for L in loads])
    assert np.all(st["q_force_1"] != 0.0)
    # the snapshot's camber line is the deformed one (the modes' part is not zero), the hinge on it
    for step, ((cx, cz), hinge) in camber.items():
        snap = rec.snapshots.at_step(step)
        np.testing.assert_array_equal(snap.camber_x, cx)
        np.testing.assert_array_equal(snap.camber_z, cz)
        assert snap.hinge == hinge
        assert abs(np.interp(hinge[0], cx, cz) - hinge[1]) < 1e-3
    # the same run with the modes held at zero: the camber lines differ by c Σ q_j φ_j (α = 0 here)
    cfg = rec.config
    flat = WithModes(Harmonic(omega=2.0, h_amp=0.1, beta_amp=0.05), ModalHarmonic((0.0, 0.0), omega=2.0))
    solver = AeroSolver(cfg)
    solver.reset(flat(0.0))
    for k in range(1, 6):
        solver.step(flat(k * cfg.dt), cfg.dt)
    cx0, cz0 = solver.camber_line()
    snap = rec.snapshots.at_step(5)
    np.testing.assert_array_equal(snap.camber_x, cx0)
    xc = (cx0 - cx0[0]) / (cx0[-1] - cx0[0])
    modal = sum(q * m.values(xc, cfg.pivot) for q, m in zip(states[4].q, cfg.modes))
    assert np.max(np.abs(modal)) > 0.02
    np.testing.assert_allclose(snap.camber_z - cz0, modal, rtol=0, atol=1e-12)


def test_rigid_recordings_have_no_modal_columns_and_old_ones_still_read(tmp_path):
    from ldvm_cosim import BodyState

    path = tmp_path / "rigid.mcap"
    with Recorder(AeroSolver(SolverConfig()), path, snapshot_every=2) as rec:
        for k in range(1, 5):
            rec.step(BodyState(alpha=0.05), 0.015)
    for p in (path, ROOT / "recordings" / "sample.mcap", ROOT / "tests" / "data" / "pre_gust_recording.mcap"):
        r = read_recording(p)
        assert r.complete and r.steps.n_rows > 0 and len(r.snapshots) > 0
        assert r.steps.n_modes == 0 and r.steps.modal("q").shape == (r.steps.n_rows, 0)
        assert not any(name.startswith("q_") for name in r.steps)


def test_replay_of_a_modal_run_plots_q_and_the_generalised_forces(tmp_path):
    pytest.importorskip("rerun")
    from rerun.chunk import RrdReader

    from ldvm_cosim.recording.replay import replay

    path = tmp_path / "modes.mcap"
    record_modal_run(path, n=20, every=5)
    out = tmp_path / "modes.rrd"
    summary = replay(path, save=out)
    modal = {"/plots/modes/q_1", "/plots/modes/q_2", "/plots/modal_forces/q_force_1", "/plots/modal_forces/q_force_2"}
    assert modal <= set(summary.entities) and "/world/foil/flap" in summary.entities
    counts = Counter()
    for ch in RrdReader(out).stream():
        if not ch.is_static:
            counts[ch.entity_path] += ch.num_rows
    for entity in modal:
        assert counts[entity] == 20, entity
    assert counts["/world/foil/camber"] == 4
    old = replay(ROOT / "tests" / "data" / "pre_gust_recording.mcap", save=tmp_path / "old.rrd")
    assert not any("modes" in e or "modal" in e for e in old.entities)


def test_the_example_flexible_foil_case_runs():
    from ldvm_cosim.case import load_case

    case = load_case(ROOT / "examples" / "cases" / "flexible_foil.toml")
    assert case.config.n_modes == 2 and case.n_steps == 524
    hist = simulate(case.config, case.motion, n_steps=3)
    np.testing.assert_array_equal(hist["q_1"], [case.motion(t).q[0] for t in hist["t"]])


def test_cycle_analysis_counts_the_power_of_a_flap_shaped_mode_as_the_flap_power():
    """A flap-shaped mode driven with q = β puts into the flow the flap's power: the modal part of
    CP, −mean C_Q q̇ c/U, matches the flapped foil's −mean Ch β̇ c/U (k = 1, 1°, cycles 2-3, within
    2 %), and a rigid run's modal part is exactly 0."""
    from ldvm_cosim.analysis import cycle_analysis
    from ldvm_cosim.modal_motion import ModalHarmonic, WithModes
    from ldvm_cosim.motion import Harmonic
    from ldvm_cosim.simulate import simulate
    from ldvm_cosim.aero.modes import Callable

    k, b0 = 1.0, math.radians(1.0)
    omega, period = 2.0 * k, math.pi / k
    mode = Callable(lambda x: np.minimum(0.0, 0.75 - x), lambda x: np.where(x > 0.75, -1.0, 0.0),
                    name="flap_mode", breaks=(0.75,))
    rigid = Harmonic.from_k(k, 1.0, 1.0)
    flexing = WithModes(rigid, ModalHarmonic(amp=(b0,), phase=(0.0,), omega=omega))
    h_m = simulate(SolverConfig(modes=(mode,), pivot=0.25), flexing, duration=3 * period)
    h_f = simulate(SolverConfig(pivot=0.25, hinge=0.75), Harmonic.from_k(k, 1.0, 1.0, beta_amp=b0),
                   duration=3 * period)
    a_m = cycle_analysis(h_m, period, cycles=(2, 3))
    a_f = cycle_analysis(h_f, period, cycles=(2, 3))
    assert a_f.cp_modes == 0.0 and a_m.cp_flap == 0.0
    assert abs(a_m.cp_modes - a_f.cp_flap) <= 0.02 * abs(a_f.cp_flap), (a_m.cp_modes, a_f.cp_flap)
    assert a_m.cp == pytest.approx(a_m.cp_heave + a_m.cp_pitch + a_m.cp_modes, rel=1e-12, abs=1e-15)
