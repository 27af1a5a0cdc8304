"""Modal camber (SolverConfig.modes, BodyState.q / q_dot, Loads.q_force): equivalences with heave and
the flap, tables against callables, Theodorsen's general result for arbitrary deformations, input
errors, the state bytes, and the shapes themselves.

Small amplitudes, LEVs off, N = 70, dt = 0.015; the first harmonic of the last of 4 cycles; errors
|Y − Y_ref| / |Y_ref| of complex amplitudes (amplitude and phase at once).
"""

import math

import numpy as np
import pytest

from ldvm_cosim import AeroSolver, BodyState, SolverConfig
from ldvm_cosim.aero.modes import Builtin, Callable, Table, beam_eigenvalue, from_spec
from ldvm_cosim.analysis import first_harmonic
from ldvm_cosim.motion import Harmonic
from ldvm_cosim.theory.deformation import mode_lift
from ldvm_cosim.theory.theodorsen import harmonic_loads

DT = 0.015


def _flap_mode(x):
    return np.minimum(0.0, 0.75 - np.asarray(x, dtype=float))


def _flap_slope(x):
    return np.where(np.asarray(x, dtype=float) > 0.75, -1.0, 0.0)


def _modal_run(cfg, k, q0, cycles=4, base=None):
    """Run q_j = Re[q0_j e^{iωt}] (and the rigid motion ``base``, a Harmonic or None) from rest;
    returns (t, cl, ch, q_force rows)."""
    omega = 2.0 * k
    q0 = np.atleast_1d(np.asarray(q0, dtype=complex))

    def state(t):
        e = np.exp(1j * omega * t)
        b = base(t) if base is not None else BodyState()
        return b.replace(q=tuple((q0 * e).real), q_dot=tuple((1j * omega * q0 * e).real))

    s = AeroSolver(cfg)
    s.reset(state(0.0))
    n = math.ceil(cycles * 2 * math.pi / omega / DT - 1e-9)
    t, cl, ch, qf = [], [], [], []
    for i in range(1, n + 1):
        loads = s.step(state(i * DT), DT)
        t.append(loads.time)
        cl.append(loads.cl)
        ch.append(loads.ch)
        qf.append(loads.q_force)
    return np.array(t), np.array(cl), np.array(ch), np.array(qf)


def _harm(t, y, k):
    return first_harmonic(t, y, 2.0 * k)[0]


def _rel(a, b):
    return abs(a - b) / abs(b)


# ------------------------------------------------------------------------------ equivalences
def test_a_uniform_mode_is_a_heave():
    """φ = 1 with q = h/c is the heave h (up): Cl within 0.5 % (first harmonic, k = 1, 3 cycles),
    and C_Q = ∫ΔC_p d(x/c) is the normal-force coefficient."""
    k, h0 = 1.0, 0.01
    cfg = SolverConfig(modes=({"kind": "polynomial", "n": 0},), pivot=0.25)
    t, cl, _, qf = _modal_run(cfg, k, h0, cycles=3)
    heave = Harmonic.from_k(k, 1.0, 1.0, h_amp=h0)
    s = AeroSolver(SolverConfig(pivot=0.25))
    s.reset(heave(0.0))
    cl_r, cn_r = [], []
    for i in range(1, len(t) + 1):
        loads = s.step(heave(i * DT), DT)
        cl_r.append(loads.cl)
        cn_r.append(loads.cn)
    err = _rel(_harm(t, cl, k), _harm(t, np.array(cl_r), k))
    assert err <= 0.005, err
    np.testing.assert_allclose(qf[:, 0], cn_r, rtol=1e-6, atol=1e-9)


def test_a_flap_shaped_mode_is_the_flap():
    """φ = min(0, x_b/c − x/c) with q = β is the flap (hinge 0.75c, k = 1, 1 degree): Cl within
    0.5 %, C_Q against Ch within 2 %."""
    k, b0 = 1.0, math.radians(1.0)
    mode = Callable(_flap_mode, _flap_slope, name="flap_mode", breaks=(0.75,))
    t, cl, _, qf = _modal_run(SolverConfig(modes=(mode,), pivot=0.25), k, b0)
    flap = Harmonic.from_k(k, 1.0, 1.0, beta_amp=b0)
    s = AeroSolver(SolverConfig(pivot=0.25, hinge=0.75))
    s.reset(flap(0.0))
    cl_r, ch_r = [], []
    for i in range(1, len(t) + 1):
        loads = s.step(flap(i * DT), DT)
        cl_r.append(loads.cl)
        ch_r.append(loads.ch)
    e_cl = _rel(_harm(t, cl, k), _harm(t, np.array(cl_r), k))
    e_q = _rel(_harm(t, qf[:, 0], k), _harm(t, np.array(ch_r), k))
    assert e_cl <= 0.005, e_cl
    assert e_q <= 0.02, e_q


def test_a_flap_shaped_mode_on_a_flapped_foil_gives_ch_itself():
    """With a flap and the flap-shaped mode together (FlapModes), the mode's weight is the hinge
    moment's: C_Q = Ch at every step, to round-off."""
    mode = Callable(_flap_mode, _flap_slope, breaks=(0.75,))
    cfg = SolverConfig(hinge=0.75, modes=(mode, {"kind": "chebyshev", "n": 2}))
    _, _, ch, qf = _modal_run(cfg, 1.0, [0.01, 0.005j], cycles=1)
    np.testing.assert_allclose(qf[:, 0], ch, rtol=1e-12, atol=1e-15)


def test_a_table_and_a_callable_of_one_shape_agree():
    """φ = x² (x = x/c) as a 41-point spline table and as a callable with finite-difference slopes:
    Cl and C_Q within 0.2 % (k = 1, 3 cycles)."""
    x = np.linspace(0.0, 1.0, 41)
    k, q0 = 1.0, 0.01
    t, cl_t, _, q_t = _modal_run(SolverConfig(modes=((x, x**2),)), k, q0, cycles=3)
    _, cl_c, _, q_c = _modal_run(SolverConfig(modes=(lambda xc: xc**2,)), k, q0, cycles=3)
    assert _rel(_harm(t, cl_t, k), _harm(t, cl_c, k)) <= 0.002
    assert _rel(_harm(t, q_t[:, 0], k), _harm(t, q_c[:, 0], k)) <= 0.002


# ------------------------------------------------------------------------------ linear theory
THEORY_MODES = {"parabolic": {"kind": "chebyshev", "n": 2},
                "beam": {"kind": "beam", "n": 1, "support": "clamped_le"}}


@pytest.mark.parametrize("k", [0.5, 2.0])
@pytest.mark.parametrize("name", sorted(THEORY_MODES))
def test_modal_lift_against_theodorsens_general_result(name, k):
    """A parabolic camber mode (T_2(2x/c − 1)) and the first cantilever mode, q0 = 0.005: the first
    harmonic of Cl within 1.5 % of L = 2πρUbC(k)Q − 2ρb² d/dt ∫w√(1−ξ²)dξ."""
    spec = THEORY_MODES[name]
    q0 = 0.005
    t, cl, _, _ = _modal_run(SolverConfig(modes=(spec,)), k, q0)
    shape = from_spec(spec)
    ref = mode_lift(k, lambda x: shape.values(x, 0.25), lambda x: shape.slopes(x, 0.25), q0).cl
    err = _rel(_harm(t, cl, k), ref)
    assert err <= 0.015, (err, _harm(t, cl, k), ref)


def test_the_general_result_reduces_to_theodorsen_for_heave_pitch_and_flap():
    for k in (0.3, 1.0, 2.5):
        h = mode_lift(k, lambda x: np.ones_like(x), lambda x: np.zeros_like(x), 0.01).cl
        a = mode_lift(k, lambda x: -(x - 0.25), lambda x: -np.ones_like(x), 0.01).cl
        b = mode_lift(k, _flap_mode, _flap_slope, 0.01, breaks=(0.75,)).cl
        assert _rel(h, harmonic_loads(k, h0=0.01, pivot=0.25).cl) < 1e-9
        assert _rel(a, harmonic_loads(k, alpha0=0.01, pivot=0.25).cl) < 1e-9
        assert _rel(b, harmonic_loads(k, beta0=0.01, pivot=0.25, hinge=0.75).cl) < 1e-8


# ------------------------------------------------------------------------------ inputs and state
def _solver():
    s = AeroSolver(SolverConfig(modes=({"kind": "chebyshev", "n": 2}, {"kind": "polynomial", "n": 1})))
    for i in range(1, 6):
        s.step(BodyState(alpha=0.01, q=(0.001 * i, 0.0), q_dot=(0.0667, 0.0)), DT)
    return s


@pytest.mark.parametrize("body,needle", [
    (dict(q=(0.0,), q_dot=(0.0, 0.0)), "BodyState.q "),
    (dict(q=(0.0, 0.0), q_dot=()), "BodyState.q_dot "),
    (dict(q=(0.0, math.nan), q_dot=(0.0, 0.0)), "BodyState.q[1]"),
    (dict(q=(0.0, 0.0), q_dot=(math.inf, 0.0)), "BodyState.q_dot[0]"),
    (dict(), "BodyState.q "),
])
@pytest.mark.parametrize("dt", [DT, 3 * DT])
def test_bad_modal_coordinates_are_refused_and_leave_the_state(body, needle, dt):
    s = _solver()
    before = s.get_state()
    with pytest.raises(ValueError, match=needle.replace("[", r"\[").replace("]", r"\]")):
        s.step(BodyState(**body), dt)
    assert s.get_state() == before


def test_modal_coordinates_are_converted_to_plain_floats():
    b = BodyState(q=np.array([1, 2.5]), q_dot=[np.float32(0.5), 1])
    assert b.q == (1.0, 2.5) and type(b.q[0]) is float and b.q_dot == (0.5, 1.0)
    for bad, needle in (("ab", "BodyState.q"), ((1.0, "x"), r"BodyState.q\[1\]"), ((True,), r"BodyState.q\[0\]"),
                        (np.zeros((2, 2)), "BodyState.q")):
        with pytest.raises(ValueError, match=needle):
            BodyState(q=bad)


def test_rollback_is_bitwise_with_modes_a_flap_and_sub_steps():
    cfg = SolverConfig(hinge=0.7, lesp_crit=0.05, modes=({"kind": "beam", "n": 1, "support": "free_free"},))

    def body(t):
        return BodyState(alpha=0.1 * math.sin(t), alpha_dot=0.1 * math.cos(t), beta=0.05 * math.sin(2 * t),
                         beta_dot=0.1 * math.cos(2 * t), q=(0.02 * math.sin(3 * t),), q_dot=(0.06 * math.cos(3 * t),))

    s = AeroSolver(cfg)
    for i in range(1, 40):
        s.step(body(i * DT), DT)
    blob = s.get_state()

    def cont():
        out = []
        for i in range(40, 60):
            dt = 2.5 * DT if i % 4 == 0 else DT
            out.append(s.step(body(s.time + dt), dt))
        return out, s.wake.x.copy(), s.get_state()

    a = cont()
    s.set_state(blob)
    b = cont()
    assert a[0] == b[0] and a[2] == b[2]
    np.testing.assert_array_equal(a[1], b[1])
    assert a[0][-1].q_force and all(math.isfinite(v) for v in a[0][-1].q_force)
    assert s.last_body.q and len(s.last_body.q_dot) == 1


def test_a_state_of_another_mode_set_is_refused():
    s = _solver()
    other = AeroSolver(SolverConfig(modes=({"kind": "chebyshev", "n": 3}, {"kind": "polynomial", "n": 1})))
    with pytest.raises(ValueError, match="different configuration"):
        other.set_state(s.get_state())


def test_no_modes_leaves_the_configuration_and_the_loads_as_they_were():
    cfg = SolverConfig(hinge=0.75)
    assert "modes" not in cfg.as_dict() and cfg == SolverConfig(hinge=0.75, modes=())
    loads = AeroSolver(cfg).step(BodyState(alpha=0.01, beta=0.01), DT)
    assert loads.q_force == ()


# ------------------------------------------------------------------------------ the configuration
def test_modes_in_the_configuration_are_hashable_and_serialisable():
    x = np.linspace(0, 1, 11)
    cfg = SolverConfig(modes=[{"kind": "beam", "n": 2, "support": "clamped_pivot"}, (x, x**3), np.sin])
    hash(cfg)
    d = cfg.as_dict()
    assert d["modes"][0] == {"kind": "beam", "n": 2, "support": "clamped_pivot"}
    assert d["modes"][1]["kind"] == "table" and len(d["modes"][1]["x"]) == 11
    assert d["modes"][2] == {"kind": "callable", "name": "numpy.sin"}
    again = SolverConfig.from_dict({**d, "modes": d["modes"][:2]})
    assert again.modes == cfg.modes[:2]
    with pytest.raises(ValueError, match=r"SolverConfig.modes\[2\].*callable"):
        SolverConfig.from_dict(d)


@pytest.mark.parametrize("spec,needle", [
    ({"kind": "spline", "n": 1}, "kind"),
    ({"kind": "beam", "n": 1, "support": "pinned"}, "support"),
    ({"kind": "beam", "n": 0, "support": "free_free"}, "n"),
    ({"kind": "chebyshev"}, "n"),
    ({"kind": "chebyshev", "n": 2, "m": 1}, "unknown"),
    (([0.0, 0.5, 0.9], [0.0, 0.1, 0.2]), "x and eta"),
    (([0.0, 0.3, 0.6, 0.9], [0.0, 0.1, 0.2, 0.3]), "cover"),
    ("beam", "dict"),
    (3.0, "give a dict"),
])
def test_bad_mode_specs_are_refused_naming_the_entry(spec, needle):
    with pytest.raises(ValueError, match=r"SolverConfig.modes\[0\]") as info:
        SolverConfig(modes=(spec,))
    assert needle in str(info.value)


def test_beam_shapes_solve_their_characteristic_equations():
    assert abs(beam_eigenvalue("cantilever", 1) - 1.8751040687) < 1e-9
    assert abs(beam_eigenvalue("cantilever", 2) - 4.6940911330) < 1e-9
    assert abs(beam_eigenvalue("free_free", 1) - 4.7300407449) < 1e-9
    x = np.linspace(0.0, 1.0, 2001)
    for support in ("clamped_le", "clamped_pivot", "free_free"):
        for n in (1, 2, 3):
            m = Builtin("beam", n, support)
            v, d = m.values(x, 0.25), m.slopes(x, 0.25)
            assert abs(np.max(np.abs(v)) - 1.0) < 1e-6
            fd = np.gradient(v, x)
            assert np.max(np.abs(fd[2:-2] - d[2:-2])) < 2e-3 * np.max(np.abs(d))
    le = Builtin("beam", 1, "clamped_le")
    assert le.values(np.array([0.0]))[0] == 0.0 and abs(le.slopes(np.array([0.0]))[0]) < 1e-12
    assert le.values(np.array([1.0]))[0] == pytest.approx(1.0)
    piv = Builtin("beam", 1, "clamped_pivot")
    assert np.all(piv.values(x[x <= 0.25], 0.25) == 0.0)  # the longer (aft) side first
    ff = Builtin("beam", 1, "free_free")  # free ends: zero moment, so zero curvature there
    xs = np.array([0.0, 1e-4, 2e-4])
    curv = np.diff(ff.slopes(xs)) / 1e-4
    assert abs(curv[0]) < 0.05


def test_a_callables_slope_by_finite_differences_and_a_tables_spline():
    c = Callable(lambda x: np.sin(2 * x))
    x = np.linspace(0.0, 1.0, 101)
    assert np.max(np.abs(c.slopes(x) - 2 * np.cos(2 * x))) < 1e-8
    t = Table(tuple(x), tuple(np.sin(2 * x)))
    assert np.max(np.abs(t.slopes(x) - 2 * np.cos(2 * x))) < 1e-5


def test_modes_keep_one_specialisation_of_the_compiled_step():
    """Rigid, flap, modes (one and three), flap and modes, sub-steps: the solver hands numba one set of
    types, so each compiled entry point has one specialisation."""
    from ldvm_cosim.aero import substep

    one = ({"kind": "chebyshev", "n": 2},)
    three = one + ({"kind": "polynomial", "n": 1}, {"kind": "beam", "n": 2, "support": "free_free"})
    for cfg in (SolverConfig(), SolverConfig(hinge=0.7), SolverConfig(modes=one), SolverConfig(modes=three),
                SolverConfig(hinge=0.7, modes=three)):
        s = AeroSolver(cfg)
        m = cfg.n_modes
        for k in range(1, 5):
            s.step(BodyState(alpha=0.01, beta=0.01 if cfg.hinge else 0.0, q=(0.001 * k,) * m, q_dot=(0.1,) * m),
                   0.03 if k % 2 else DT)
    assert len(substep.advance.signatures) == 1, substep.advance.signatures
