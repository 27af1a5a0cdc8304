"""Vertical gusts (AeroSolver.step's ``gust``, docs/formulation.md §14): zero gust changes nothing to
the bit, bad input is refused, the state carries the history, and the loads follow Küssner and
Sears on a fixed flat plate."""

import math
from dataclasses import replace

import numpy as np
import pytest

from ldvm_cosim import AeroSolver, BodyState, SolverConfig
from ldvm_cosim.aero.gust import GustHistory
from ldvm_cosim.atmosphere import Harmonic, OneMinusCosine, SharpEdged, Tabulated, gust_from_dict
from ldvm_cosim.motion import Harmonic as HarmonicMotion
from ldvm_cosim.simulate import simulate

LEV_CFG = SolverConfig(pivot=1 / 3, hinge=0.75, lesp_crit=0.11, dt=0.015)
MOTION = HarmonicMotion(omega=1.5, alpha_amp=math.radians(30), alpha_phase=0.3, h_amp=0.5, h_phase=-math.pi / 2,
                        beta_amp=math.radians(10), beta_phase=1.0)


def _run(solver, k0, k1, gust=None, dt=0.015):
    out = []
    for k in range(k0, k1):
        t = k * dt
        if gust is None:
            out.append(solver.step(MOTION(t), 0.03 if k % 7 == 0 else dt))
        else:
            out.append(solver.step(MOTION(t), 0.03 if k % 7 == 0 else dt, gust=gust(t)))
    return out


def test_zero_gust_is_bit_for_bit_no_gust_argument_on_an_lev_run():
    """An LEV-shedding, flapped, sub-stepped run: gust=0.0 (and -0.0, and a numpy zero) gives the
    same loads, wake and state bytes as no argument."""
    a, b = AeroSolver(LEV_CFG), AeroSolver(LEV_CFG)
    a.reset(MOTION(0.0))
    b.reset(MOTION(0.0))
    ref = _run(a, 1, 200)
    zeros = (0.0, -0.0, np.float64(0.0), 0)
    got = _run(b, 1, 200, gust=lambda t: zeros[int(round(t / 0.015)) % 4])
    assert max(l.n_lev for l in ref) > 0
    assert [l.as_dict() for l in got] == [l.as_dict() for l in ref]
    for f in ("x", "z", "gamma", "kind", "birth", "vx", "vz"):
        np.testing.assert_array_equal(getattr(a.wake, f), getattr(b.wake, f), err_msg=f)
    assert a.get_state() == b.get_state()


@pytest.mark.parametrize("bad", [math.nan, math.inf, -math.inf, "0.1", True, 1 + 0j, None, 1.0e4, -1.001e3])
def test_a_bad_gust_is_refused_naming_it_and_the_state_is_unchanged(bad):
    s = AeroSolver(SolverConfig(lesp_crit=0.15))
    for k in range(1, 6):
        s.step(BodyState(alpha=0.2), 0.015, gust=0.05)
    before = s.get_state()
    with pytest.raises(ValueError, match="gust"):
        s.step(BodyState(alpha=0.2), 0.015, gust=bad)
    assert s.get_state() == before


def test_the_gust_limit_is_speed_limit_times_u_ref():
    s = AeroSolver(SolverConfig(u_ref=2.0))
    s.step(BodyState(), 0.015, gust=2.0e3)  # at the limit: accepted
    with pytest.raises(ValueError, match="gust"):
        s.step(BodyState(), 0.015, gust=2.0e3 * (1 + 1e-12))


def test_rollback_with_a_gust_is_bitwise():
    """The state bytes carry the gust history: a restored solver, and the same solver rolled back,
    continue bit for bit."""
    gust = OneMinusCosine(0.3, length=1.5, start=0.2)
    a = AeroSolver(LEV_CFG)
    a.reset(MOTION(0.0))
    _run(a, 1, 90, gust)
    blob = a.get_state()
    assert a.gust_history.w.max() > 0.1
    ref = _run(a, 90, 180, gust)
    b = AeroSolver(LEV_CFG)
    b.set_state(blob)
    assert [l.as_dict() for l in _run(b, 90, 180, gust)] == [l.as_dict() for l in ref]
    assert b.get_state() == a.get_state()
    a.set_state(blob)
    assert [l.as_dict() for l in _run(a, 90, 180, gust)] == [l.as_dict() for l in ref]
    np.testing.assert_array_equal(a.gust_history.x, b.gust_history.x)


def test_a_long_step_interpolates_the_gust_linearly_in_time():
    """dt = 3 config.dt is three sub-steps whose inputs go linearly from the last input to the new
    one: the same as three steps given those inputs (binary-exact steps, a body at rest)."""
    cfg = SolverConfig(dt=1 / 64, lesp_crit=0.2)
    body = BodyState(alpha=0.15)
    a, b = AeroSolver(cfg), AeroSolver(cfg)
    a.reset(body)
    b.reset(body)
    for s in (a, b):
        s.step(body, 1 / 64, gust=0.1)
    la = a.step(body, 3 / 64, gust=0.4)
    for k in range(1, 4):
        lb = b.step(body, 1 / 64, gust=0.1 + (0.4 - 0.1) * (k / 3))
    assert la.as_dict() == lb.as_dict()
    np.testing.assert_array_equal(a.gust_history.w, b.gust_history.w)
    np.testing.assert_array_equal(a.wake.z, b.wake.z)


def test_the_history_is_the_leading_edge_path_and_is_pruned_behind_the_wake():
    cfg = SolverConfig(dt=0.05, wake=SolverConfig().wake.__class__(remove_beyond=2.0))
    s = AeroSolver(cfg)
    s.reset(BodyState())
    for k in range(1, 301):
        s.step(BodyState(), 0.05, gust=0.01 * math.sin(0.3 * k))
    g = s.gust_history
    assert np.all(np.diff(g.x) < 0) and np.all(np.diff(g.t) > 0)
    np.testing.assert_allclose(g.x, -0.25 - g.t, rtol=0, atol=1e-12)  # LE at rest in the fluid frame: X = −x_p − Ut
    assert g.last == g.w[-1] == 0.01 * math.sin(0.3 * 300)
    # the history reaches one chord beyond the farthest vortex (one point more), not to the start
    reach = s.wake.x.max() + 1.0
    assert g.x[1] <= reach < g.x[0] and g.t[0] > 5.0
    # the field: the input when the LE was at X
    np.testing.assert_allclose(g.velocity_at(g.x[5:8]), g.w[5:8], rtol=0, atol=0)
    assert g.velocity_at(np.array([g.x[-1] - 1.0]))[0] == g.last  # upstream of the LE: the newest input


def test_kussner_sharp_edged_gust_on_a_fixed_flat_plate():
    """Cl / (2π w/U) against Küssner's ψ(s) within 0.01 for s ≥ 2: at dt = 0.0075 up to s = 6
    (measured 0.0052 at most, at s = 2.025), and at dt = 0.015 from s = 2.1 to 10 (measured 1.5e-4).
    At dt = 0.015 the two steps in which the front leaves the trailing edge are off by 0.0154 and
    -0.0133 (s = 2.01, 2.04), from the difference rates of A_n there: see docs/validation/gusts.md."""
    from ldvm_cosim.validation.gusts import kussner_error

    assert kussner_error(s_end=6.0, dt=0.0075, s_from=2.0, every=3) < 0.01
    assert kussner_error(s_end=10.0, dt=0.015, s_from=2.1, every=5) < 0.01


@pytest.mark.parametrize("k", [0.5, 1.0, 2.0])
def test_sears_first_harmonic(k):
    """First harmonic of Cl in a sinusoidal gust against Sears' function referred to the leading
    edge, S(k) e^{-ik}: complex amplitude within 2 % (measured 0.30 %, 0.57 %, 0.84 %)."""
    from ldvm_cosim.validation.gusts import sears_error

    err, amp, phase = sears_error(k, cycles=4, dt=0.015)
    assert err < 0.02, (err, amp, phase)


@pytest.mark.validation
def test_sears_first_harmonic_k01():
    """k = 0.1 over 3 cycles at dt = 0.05 (14–60 s; measured 0.20 %)."""
    from ldvm_cosim.validation.gusts import sears_error

    err, amp, phase = sears_error(0.1, cycles=3, dt=0.05)
    assert err < 0.02, (err, amp, phase)


def test_a_plunge_in_a_uniform_gust_of_the_same_speed_is_the_plate_at_rest():
    """A gust uniform over the plate and its whole wake (white box: a history whose only point
    lies far downstream) and a plunge at ḣ = w: the flow relative to the plate is that of the plate
    without either, so the loads are the same (to round-off) — here at α = 0.1 with a flap. (A
    convected gust front is not a plunge: it reaches the chord's points one after the other.)"""
    cfg = SolverConfig(hinge=0.8, dt=0.015)
    w, n = 0.2, 150
    ref, moving = AeroSolver(cfg), AeroSolver(cfg)
    ref.reset(BodyState(alpha=0.1, beta=0.05))
    moving.reset(BodyState(alpha=0.1, beta=0.05, h=0.0, h_dot=w))
    moving._st = replace(moving._st, gust=GustHistory(np.array([0.0]), np.array([1e9]), np.array([w]), w))
    cl_ref, cl = [], []
    for k in range(1, n + 1):
        cl_ref.append(ref.step(BodyState(alpha=0.1, beta=0.05), 0.015).cl)
        cl.append(moving.step(BodyState(alpha=0.1, beta=0.05, h=w * k * 0.015, h_dot=w), 0.015, gust=w).cl)
    np.testing.assert_allclose(cl, cl_ref, rtol=0, atol=1e-9)
    # the wake after step n is convected to t_{n+1}, where the plunging plate will be at h = w (n + 1) dt
    np.testing.assert_allclose(moving.wake.z - w * (n + 1) * 0.015, ref.wake.z, rtol=0, atol=1e-9)
    assert abs(cl_ref[-1]) > 0.5


def test_lev_shedding_under_a_strong_one_minus_cosine_gust_runs_without_spikes():
    """w/U = 0.5, H = 2 chords, on a plate at 5° that sheds LEVs: finite, bounded loads, no
    step-to-step jump beyond the odd–even alternation of LEV shedding (docs/formulation.md §12:
    0.31 at most there; measured here: max |Cl| 2.72, largest step-to-step change 0.32)."""
    cfg = SolverConfig(lesp_crit=0.15, dt=0.015)
    gust = OneMinusCosine(0.5, length=2.0, start=0.3)
    hist = simulate(cfg, lambda t: BodyState(alpha=math.radians(5)), duration=7.0, gust=gust)
    cl = hist["cl"]
    assert np.all(np.isfinite(cl)) and np.all(np.isfinite(hist["cd"]))
    assert hist["n_lev"][-1] > 10
    assert np.abs(cl).max() < 6.0
    assert np.abs(np.diff(cl)).max() < 0.5
    np.testing.assert_array_equal(hist["gust"], [gust(k * 0.015) for k in range(1, len(cl) + 1)])


def test_simulate_with_a_gust_is_the_manual_steps():
    cfg = SolverConfig(lesp_crit=0.2, dt=0.015)
    gust = Harmonic.from_k(1.0, 0.05, phase=-math.pi / 2)
    body = BodyState(alpha=0.1)
    hist = simulate(cfg, lambda t: body, n_steps=60, gust=gust)
    s = AeroSolver(cfg)
    s.reset(body)
    cl = [s.step(body, 0.015, gust=gust(k * 0.015)).cl for k in range(1, 61)]
    assert np.array_equal(hist["cl"], cl)


def test_profiles():
    assert SharpEdged(0.2, start=1.0)(0.99) == 0.0 and SharpEdged(0.2, start=1.0)(1.0) == 0.2
    g = OneMinusCosine(0.4, length=2.0, start=1.0, chord=2.0, u_ref=4.0)  # 2H c / U = 2 time units
    assert g(0.9) == 0.0 and g(3.1) == 0.0 and g.duration == 2.0
    assert g(2.0) == pytest.approx(0.4) and g(1.5) == pytest.approx(0.2)
    h = Harmonic.from_k(0.5, 0.1, chord=2.0, u_ref=3.0, phase=0.2)
    assert h.omega == pytest.approx(1.5) and h(1.0) == pytest.approx(0.1 * math.cos(1.5 + 0.2))
    assert Harmonic(0.1, 1.0, start=2.0)(1.0) == 0.0
    t = Tabulated([0.0, 1.0, 3.0], [0.0, 0.2, -0.2])
    assert t(0.5) == pytest.approx(0.1) and t(2.0) == pytest.approx(0.0) and t(9.0) == -0.2 and t(-1) == 0.0


def test_gust_from_dict_and_its_errors(tmp_path):
    assert gust_from_dict({"kind": "sharp", "amplitude": 0.1}) == SharpEdged(0.1, 0.0)
    assert gust_from_dict({"kind": "1-cos", "amplitude": 0.1, "length": 3}) == OneMinusCosine(0.1, 3.0)
    h = gust_from_dict({"kind": "harmonic", "amplitude": 0.1, "k": 0.5, "phase_deg": 90}, chord=2.0, u_ref=2.0)
    assert h.omega == pytest.approx(1.0) and h.phase == pytest.approx(math.pi / 2)
    (tmp_path / "g.csv").write_text("time,velocity\n0,0\n1,0.3\n")
    assert gust_from_dict({"kind": "tabulated", "path": "g.csv"}, base=tmp_path)(0.5) == pytest.approx(0.15)
    for d, word in [({"kind": "gale"}, "kind"), ({"kind": "sharp"}, "amplitude"),
                    ({"kind": "sharp", "amplitude": "x"}, "amplitude"),
                    ({"kind": "sharp", "amplitude": 0.1, "speed": 1}, "speed"),
                    ({"kind": "one_minus_cosine", "amplitude": 0.1, "length": -1}, "length"),
                    ({"kind": "harmonic", "amplitude": 0.1}, "k"),
                    ({"kind": "harmonic", "amplitude": 0.1, "k": 0.5, "omega": 1}, "omega"),
                    ({"kind": "tabulated", "path": "g.csv", "time_column": "t"}, "'t'")]:
        with pytest.raises((ValueError, FileNotFoundError), match=word):
            gust_from_dict(d, base=tmp_path)


def test_a_case_file_with_a_gust_section():
    from ldvm_cosim.case import parse_case

    text = """
[solver]
dt = 0.015
[motion]
kind = "constant"
alpha_deg = 2.0
[gust]
kind = "one_minus_cosine"
amplitude = 0.1
length = 2.0
[run]
n_steps = 20
"""
    case = parse_case(text)
    assert case.gust == OneMinusCosine(0.1, 2.0)
    with pytest.raises(ValueError, match="length"):
        parse_case(text.replace("length = 2.0", "length = 0.0"))


def test_the_recording_carries_the_gust_and_old_recordings_still_read(tmp_path):
    from pathlib import Path

    from ldvm_cosim.recording import Recorder, read_recording

    cfg = SolverConfig(dt=0.015)
    gust = OneMinusCosine(0.1, length=0.5)
    with Recorder(AeroSolver(cfg), tmp_path / "g.mcap") as rec:
        hist = simulate(None, lambda t: BodyState(alpha=0.05), n_steps=40, solver=rec.solver, stepper=rec, gust=gust)
    steps = read_recording(tmp_path / "g.mcap").steps
    np.testing.assert_array_equal(steps["gust"], hist["gust"])
    np.testing.assert_array_equal(steps["cl"], hist["cl"])
    # tests/data/pre_gust_recording.mcap: 20 steps recorded by the code before gusts existed
    old = read_recording(Path(__file__).resolve().parent / "data" / "pre_gust_recording.mcap")
    assert old.complete and old.steps.n_rows == 20 and len(old.snapshots) == 2
    assert "gust" not in list(old.steps) and "cl" in list(old.steps)  # read with its own schema


def test_the_gust_command_gives_a_section_response(tmp_path, capsys):
    import json

    from ldvm_cosim.cli import main
    from ldvm_cosim.commands.gust import parse_gust_case

    from pathlib import Path

    example = Path(__file__).resolve().parents[1] / "examples" / "gusts" / "section_one_minus_cosine.toml"
    text = example.read_text()
    case = tmp_path / "g.toml"
    case.write_text(text.replace("duration = 20.0", "duration = 3.0").replace("length = 5.0", "length = 1.0"))
    assert main(["gust", str(case), "--json", "--out", str(tmp_path / "h.csv")]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["n_steps"] == 200 and out["gust_peak"]["value"] == pytest.approx(0.05, abs=1e-3)
    assert 0 < out["h_over_b_peak"]["t"] <= 3.0 + 1e-9 and out["cl_peak"]["value"] > 0.05
    assert (tmp_path / "h.csv").is_file()
    with pytest.raises(ValueError, match="speed_index"):
        parse_gust_case(text.replace("speed_index = 2.0", "speed_index = -1"))
    with pytest.raises(ValueError, match="wind"):
        parse_gust_case(text + "\n[wind]\nx = 1\n")


def test_the_fmu_adapter_passes_the_gust_and_refuses_a_bad_one():
    """The adapter behind the FMU: ``gust_velocity`` is the step's gust (the loads of the API);
    a NaN fails the step (discard) with the instance unchanged."""
    from ldvm_cosim.fmu.aero.adapter import AeroAdapter
    from ldvm_cosim.fmu.aero.variables import vr_of

    a = AeroAdapter()
    a.setup_experiment(0.0)
    a.enter_initialisation()
    a.exit_initialisation()
    s = AeroSolver(SolverConfig())
    s.reset(BodyState())
    for k in range(1, 6):
        a.set("Real", [vr_of("gust_velocity")], [0.02 * k])
        assert a.do_step(a.time, 0.015)
        want = s.step(BodyState(), 0.015, gust=0.02 * k)
        assert a.get("Real", [vr_of("Cl")]) == [want.cl]
    before = a.solver.get_state()
    a.set("Real", [vr_of("gust_velocity")], [math.nan])
    assert not a.do_step(a.time, 0.015)
    assert "gust" in a.get("String", [vr_of("last_error")])[0]
    assert a.solver.get_state() == before


def test_sears_function_limits():
    from ldvm_cosim.theory.sears import gust_lift_coefficient, sears, sears_le

    assert sears(0.0) == pytest.approx(1.0) and sears_le(0.0) == pytest.approx(1.0)
    k = np.array([5.0, 20.0, 80.0])
    np.testing.assert_allclose(np.abs(sears(k)) * np.sqrt(2 * np.pi * k), 1.0, atol=0.02)
    assert gust_lift_coefficient(0.5, 0.1, "mid") == pytest.approx(2 * np.pi * 0.1 * sears(0.5))
    with pytest.raises(ValueError, match="reference"):
        gust_lift_coefficient(0.5, reference="te")
