"""The two-way section + plate (ldvm_cosim.structure.section_plate): natural frequencies of the assembled
(K, M) against Newmark's free vibration and against the one-way model, SectionWithPlate reproduced when
the coupling integrals vanish, energy conservation in vacuo and the energy balance of a coupled
aerofoil run, bitwise state restore and refused input. docs/structure_plate.md gives the equations.
"""

import dataclasses
import math

import numpy as np
import pytest
from scipy.linalg import eigh

from ldvm_cosim import AeroSolver, BodyState, SolverConfig
from ldvm_cosim.coupling import ExplicitStaggered, ImplicitIterative
from ldvm_cosim.structure import SectionParameters, Spring, TypicalSection
from ldvm_cosim.structure.plate import FlexiblePlate, SectionWithPlate, plate_mass_from_ratio
from ldvm_cosim.structure.section_plate import CoupledSectionPlate, plate_rigid_mass_matrix, section_plate

DT = 0.02
PARAMS = SectionParameters(mu=20.0, a=-0.5, x_alpha=0.1, r_alpha2=0.25, omega_h=0.5)
FLAP = SectionParameters(mu=20.0, a=-0.5, x_alpha=0.1, r_alpha2=0.25, omega_h=0.5, c=0.5, x_beta=0.03,
                         r_beta2=0.012, omega_beta=2.0)


def beams(support, n):
    return [{"kind": "beam", "n": k, "support": support} for k in range(1, n + 1)]


def parts(support="clamped_le", params=PARAMS, n=2, damping=0.0, stiffness=0.5, springs=None, **kw):
    cfg = SolverConfig(modes=beams(support, n), dt=DT, n_nodes=40, n_fourier=20, pivot=params.pivot_fraction,
                       hinge=params.hinge_fraction)
    section = TypicalSection.for_aerofoil(params, cfg, 4.0, springs=springs)
    plate = FlexiblePlate.from_config(cfg, plate_mass_from_ratio(5.0), stiffness, damping=damping, **kw)
    return cfg, section, plate


def vector(body):
    return np.array([body.h, body.alpha, body.beta, *body.q, body.h_dot, body.alpha_dot, body.beta_dot,
                     *body.q_dot])


def crossings_period(t, y):
    up = np.nonzero((y[:-1] < 0) & (y[1:] >= 0))[0]
    tc = t[up] - y[up] * (t[up + 1] - t[up]) / (y[up + 1] - y[up])
    return float(np.mean(np.diff(tc)))


# ----------------------------------------------------------------------------- (a) natural frequencies
def test_assembled_matrices():
    _, section, plate = parts()
    s = CoupledSectionPlate(section, plate)
    m = s.mass_matrix
    np.testing.assert_array_equal(m[:2, :2], section.mass_matrix)          # "included": the section's own
    np.testing.assert_array_equal(m[2:, 2:], plate.mass_matrix)
    np.testing.assert_array_equal(m[2:, :2], plate.coupling[:, :2])
    np.testing.assert_array_equal(m[:2, 2:], plate.coupling[:, :2].T)
    assert np.all(s.stiffness_matrix[:2, 2:] == 0) and np.all(s.damping_matrix[:2, 2:] == 0)
    # the plate's rigid-body inertia, uniform m: m c, −m c²(½ − ξ_p), m c³(⅓ − ξ_p + ξ_p²)
    mp, c, xp = plate_mass_from_ratio(5.0), 1.0, 0.25
    np.testing.assert_allclose(plate_rigid_mass_matrix(plate, 2),
                               [[mp * c, -mp * c**2 * (0.5 - xp)], [-mp * c**2 * (0.5 - xp),
                                                                    mp * c**3 * (1 / 3 - xp + xp**2)]], rtol=1e-13)
    added = CoupledSectionPlate(section, plate, plate_rigid_mass="added")
    np.testing.assert_allclose(added.mass_matrix[:2, :2], section.mass_matrix + plate_rigid_mass_matrix(plate, 2),
                               rtol=1e-15)


def test_free_vibration_frequencies_are_the_generalised_eigenvalues():
    _, section, plate = parts("clamped_le")
    s = CoupledSectionPlate(section, plate)
    w2, vecs = eigh(s.stiffness_matrix, s.mass_matrix)
    omega = np.sqrt(w2)
    np.testing.assert_allclose(s.natural_frequencies(), omega, rtol=1e-14)
    for i in range(4):
        dt = 2 * math.pi / omega[i] / 100
        x0 = 1e-3 * vecs[:, i] / np.max(np.abs(vecs[:, i]))
        s.reset(BodyState(h=x0[0], alpha=x0[1], q=tuple(x0[2:]), q_dot=(0.0, 0.0)))
        ys, ts = [x0], [0.0]
        for _ in range(600):
            s.step(np.zeros(4), dt)
            ys.append(s.displacement)
            ts.append(s.time)
        ys = np.array(ys)
        k = int(np.argmax(np.abs(x0)))
        period = crossings_period(np.array(ts), ys[:, k])
        # Newmark's average acceleration keeps the mode and lengthens its period: ω_h dt = 2 arctan(ω dt/2)
        newmark = 2 * math.pi * dt / (2 * math.atan(omega[i] * dt / 2))
        assert period / newmark - 1 == pytest.approx(0.0, abs=1e-6)
        err = period * omega[i] / (2 * math.pi) - 1
        assert err == pytest.approx((omega[i] * dt) ** 2 / 12, rel=0.01) and abs(err) < 5e-4
        # every DOF moves in the mode shape (no other mode excited)
        np.testing.assert_allclose(ys[:, :] @ s.mass_matrix @ vecs[:, [j for j in range(4) if j != i]], 0.0,
                                   atol=1e-14)


def test_two_way_frequencies_differ_from_the_one_way_model():
    _, section, plate = parts("clamped_le")
    two = CoupledSectionPlate(section, plate).natural_frequencies()
    one = np.sort(np.concatenate([np.sqrt(eigh(section.stiffness_matrix, section.mass_matrix, eigvals_only=True)),
                                  plate.natural_frequencies()]))
    rel = two / one - 1
    # measured: heave −0.38 %, pitch −3.6 %, plate mode 1 +68 % (the clamp moves: its base is not fixed)
    assert abs(rel[0]) > 1e-3 and rel[1] < -0.02 and rel[2] > 0.5
    # in time: a plate displacement alone leaves the one-way section at rest, and moves the two-way one
    start = BodyState(q=(1e-3, 0.0), q_dot=(0.0, 0.0))
    models = [section_plate(*parts("clamped_le")[1:], model=m) for m in ("one_way", "two_way")]
    for m in models:
        m.reset(start)
        for _ in range(50):
            m.step(np.zeros(4), 0.05)
    one_way, two_way = (m.body_state() for m in models)
    assert one_way.h == 0.0 and one_way.alpha == 0.0
    assert abs(two_way.alpha) > 1e-5 and abs(two_way.h) > 1e-5


# ----------------------------------------------------------------------------- (b) vanishing coupling
@pytest.mark.parametrize("a", [-0.5, 0.0, 0.4])
def test_free_free_uniform_plate_reproduces_the_one_way_model(a):
    params = SectionParameters(mu=20.0, a=a, x_alpha=0.1, r_alpha2=0.25, omega_h=0.5)
    one, two = (cls(*parts("free_free", params, damping=0.02)[1:]) for cls in (SectionWithPlate, CoupledSectionPlate))
    # free–free modes of a uniform plate are orthogonal to 1 and ξ: S_h = S_α = 0 for any pivot
    assert np.max(np.abs(two.coupling)) < 1e-13 * np.max(two.mass_matrix)
    init = BodyState(alpha=0.05, h=0.01, q=(1e-3, -5e-4), q_dot=(0.0, 2e-3))
    one.reset(init)
    two.reset(init)
    rng = np.random.default_rng(0)
    for _ in range(300):
        f = rng.normal(size=4) * 0.01
        d = vector(one.step(f, DT)) - vector(two.step(f, DT))
    # measured ≤ 3.3e-13 (the coupling integrals' quadrature residue is ≤ 3e-15 of M)
    assert np.max(np.abs(d)) < 1e-12 * np.max(np.abs(vector(one.body_state())))
    np.testing.assert_allclose(two.force, one.force, rtol=0, atol=0)


def test_with_the_coupling_set_to_zero_the_models_agree_to_round_off_also_with_springs():
    springs = {"alpha": Spring(cubic=40.0), "h": Spring(freeplay=0.01)}
    ms = []
    for cls in (SectionWithPlate, CoupledSectionPlate):
        _, section, plate = parts("clamped_le", springs=springs)
        plate.coupling = np.zeros_like(plate.coupling)
        ms.append(cls(section, plate))
    one, two = ms
    init = BodyState(alpha=0.1, h=0.02, q=(1e-3, 0.0), q_dot=(0.0, 0.0))
    one.reset(init)
    two.reset(init)
    rng = np.random.default_rng(3)
    for _ in range(200):
        f = rng.normal(size=4) * 0.05
        d = vector(one.step(f, DT)) - vector(two.step(f, DT))
    assert two.newton_iterations > 0
    assert np.max(np.abs(d)) < 1e-11 * np.max(np.abs(vector(one.body_state())))


def test_flap_modes_feel_the_flap():
    _, section, plate = parts("free_free", FLAP)
    s = CoupledSectionPlate(section, plate)
    assert s.ndof == 3 and s.mass_matrix.shape == (5, 5)
    assert np.max(np.abs(s.coupling[:, 2])) > 1e-3       # free–free modes are not orthogonal to the flap
    s.reset(BodyState(beta=0.02))
    for _ in range(20):
        s.step(np.zeros(5), DT)
    assert abs(s.body_state().q[0]) > 0 and s.body_state().beta != 0.0


def test_a_stiff_plate_is_the_rigid_section():
    _, section, plate = parts("clamped_le", stiffness=1e8)
    s = CoupledSectionPlate(section, plate)
    rigid = TypicalSection.for_aerofoil(PARAMS, SolverConfig(pivot=0.25), 4.0)
    init = BodyState(alpha=0.05, h=0.01)
    s.reset(init)
    rigid.reset(init)
    for k in range(200):
        f = [0.01 * math.sin(0.1 * k), 0.002]
        s.step(f + [0.0, 0.0], DT)
        rigid.step(f, DT)
    np.testing.assert_allclose(s.displacement[:2], rigid.displacement, rtol=1e-6, atol=1e-9)


# ----------------------------------------------------------------------------- (c) energy
def test_energy_is_conserved_in_vacuo():
    _, section, plate = parts("clamped_le", n=3)
    start = BodyState(h=0.02, alpha=-0.03, alpha_dot=0.01, q=(1e-3, -2e-4, 1e-4), q_dot=(0.0, 0.01, 0.0))
    s = CoupledSectionPlate(section, plate, initial=start)
    e0 = s.energy()
    drift = 0.0
    for _ in range(2000):
        s.step(np.zeros(5), 0.05)
        drift = max(drift, abs(s.energy() - e0))
    assert drift < 1e-10 * e0                       # measured 4.6e-13
    assert abs(s.energy_balance()["residual"]) < 1e-12 * e0


def test_energy_balance_is_exact_for_the_integrator_with_damping_and_loads():
    damped = dataclasses.replace(PARAMS, zeta_alpha=0.05, zeta_h=0.02)
    _, section, plate = parts("clamped_le", damped, damping=[0.02, 0.1])
    s = CoupledSectionPlate(section, plate)
    rng = np.random.default_rng(1)
    for _ in range(400):
        s.step(rng.normal(size=4) * 0.01, 0.03)
    eb = s.energy_balance()
    assert eb["dissipated"] > 0 and eb["work_inertial"] != 0
    assert eb["work_aero"] == eb["work_aero_rigid"] + eb["work_aero_modal"]
    scale = abs(eb["work_aero"]) + eb["dissipated"] + abs(eb["delta_energy"])
    assert abs(eb["residual"]) < 1e-12 * scale
    # set_loads re-books the last step's work with the replaced force: the residual is then the energy
    # that the replacement (a coupling master's correction) created, Σ ½(Q_new − Q_used)·Δx
    created = 0.0
    for _ in range(100):
        x0 = s.displacement
        s.step(rng.normal(size=4) * 0.01, 0.03)
        old, new = s.force, rng.normal(size=4) * 0.01
        s.set_loads(new)
        created += 0.5 * float((new - old) @ (s.displacement - x0))
    assert abs(s.energy_balance()["residual"] - created) < 1e-12 * scale


def coupled_run(master, n=300, model=CoupledSectionPlate, **kw):
    cfg, section, plate = parts("clamped_le", damping=0.02)
    s = model(section, plate)
    hist = master(AeroSolver(cfg), s, initial=BodyState(alpha=0.05, q=(0.0, 0.0), q_dot=(0.0, 0.0)), **kw).run(n, DT)
    return hist, s


def relative_residual(eb):
    return eb["residual"] / max(abs(eb["work_aero"]), abs(eb["delta_energy"]), eb["dissipated"])


def test_energy_balance_of_a_coupled_aerofoil_run_implicit():
    hist, s = coupled_run(ImplicitIterative)
    eb = s.energy_balance()
    assert hist.unconverged_steps == 0
    assert eb["work_aero_rigid"] > 0 > eb["work_aero_modal"]   # the release drives the section; the air damps the modes
    # measured −2.0e-7 of the largest term: the implicit master's tolerance (rtol 1e-5 on the loads)
    assert abs(relative_residual(eb)) < 2e-6
    assert hist["alpha"][-1] == s.body_state().alpha and hist["q_1"][-1] == s.body_state().q[0]


def test_explicit_master_drives_it_and_rolls_back():
    hist, s = coupled_run(ExplicitStaggered, n=100)
    # the staggered scheme's own energy error (the loads lag the motion); measured −2.2e-3 (1.1e-2 at 300 steps)
    assert 1e-5 < abs(relative_residual(s.energy_balance())) < 5e-2
    assert np.all(np.isfinite(hist["q_2"]))


# ----------------------------------------------------------------------------- (d) state and refusals
def test_state_round_trip_is_bitwise():
    _, section, plate = parts("clamped_le", damping=0.05, springs={"alpha": Spring(cubic=10.0)})
    s = CoupledSectionPlate(section, plate, initial=BodyState(alpha=0.05, q=(1e-3, 0.0), q_dot=(0.0, 0.0)))
    for k in range(5):
        s.step([0.01 * k, -0.002, 0.001, 0.0], DT)
    s.set_loads([0.0, 0.001, 0.0, 0.002])
    blob = s.get_state()
    ref = [s.step([0.003, 0.001, 0.0, -0.001], DT) for _ in range(5)]
    ref_blob, ref_eb = s.get_state(), s.energy_balance()
    s.set_state(blob)
    assert s.get_state() == blob
    again = [s.step([0.003, 0.001, 0.0, -0.001], DT) for _ in range(5)]
    assert again == ref and s.get_state() == ref_blob and s.energy_balance() == ref_eb
    for other in (CoupledSectionPlate(section, plate, plate_rigid_mass="added"),
                  CoupledSectionPlate(*parts("clamped_le", damping=0.06)[1:])):
        with pytest.raises(ValueError, match="different structure"):
            other.set_state(blob)


def test_bad_input_is_refused_and_leaves_the_state_unchanged():
    _, section, plate = parts("clamped_le")
    s = CoupledSectionPlate(section, plate, initial=BodyState(alpha=0.01, q=(1e-3, 0.0), q_dot=(0.0, 0.0)))
    s.step(np.zeros(4), DT)
    blob = s.get_state()
    for loads, dt, needle in (([0.0] * 3, DT, "4 components, got 3"), ([0.0, np.inf, 0.0, 0.0], DT, "not finite"),
                              ("abc", DT, "loads = 'abc'"), (np.zeros(4), -1.0, "dt = -1.0"),
                              (np.zeros(4), "x", "dt = 'x'"), (np.zeros(4), math.nan, "dt = nan")):
        with pytest.raises(ValueError, match=needle):
            s.step(loads, dt)
        assert s.get_state() == blob
    with pytest.raises(ValueError, match="4 components"):
        s.set_loads([1.0])
    for body, needle in ((BodyState(q=(0.1,), q_dot=(0.0,)), "q and q_dot need 2"),
                         (BodyState(beta=0.1), "beta = 0.1"), (BodyState(h=math.inf), "finite")):
        with pytest.raises(ValueError, match=needle):
            s.reset(body)
        assert s.get_state() == blob
    with pytest.raises(ValueError, match="BodyState"):
        s.reset({"alpha": 0.1})
    with pytest.raises(ValueError, match="not an ldvm-cosim solver state"):
        s.set_state(b"garbage!" * 8)
    assert s.get_state() == blob


def test_a_newton_failure_leaves_the_state_unchanged():
    _, section, plate = parts("clamped_le", springs={"alpha": Spring(cubic=1e3)})
    section.max_newton = 1
    s = CoupledSectionPlate(section, plate, initial=BodyState(alpha=0.3))
    blob = s.get_state()
    with pytest.raises(RuntimeError, match="Newton"):
        s.step([0.0, 50.0, 0.0, 0.0], 0.5)
    assert s.get_state() == blob


def test_bad_parameters_name_themselves():
    cfg, section, plate = parts("clamped_le")
    with pytest.raises(ValueError, match="plate_rigid_mass = 'both'"):
        CoupledSectionPlate(section, plate, plate_rigid_mass="both")
    with pytest.raises(ValueError, match="plate pivot = 0.4"):
        CoupledSectionPlate(section, FlexiblePlate(beams("clamped_le", 2), 1.0, 1.0, pivot=0.4))
    with pytest.raises(ValueError, match="plate hinge = 0.8"):
        CoupledSectionPlate(section, FlexiblePlate(beams("clamped_le", 2), 1.0, 1.0, hinge=0.8))
    with pytest.raises(ValueError, match="plate rho = 2.0"):
        CoupledSectionPlate(section, FlexiblePlate(beams("clamped_le", 2), 1.0, 1.0, rho=2.0))
    with pytest.raises(ValueError, match="newmark"):
        CoupledSectionPlate(section, FlexiblePlate(beams("clamped_le", 2), 1.0, 1.0, newmark=(0.6, 0.3025)))
    with pytest.raises(ValueError, match="prescribed motion"):
        CoupledSectionPlate(section, FlexiblePlate(beams("clamped_le", 2), 1.0, 1.0, motion=lambda t: BodyState()))
    with pytest.raises(ValueError, match="section must be a TypicalSection"):
        CoupledSectionPlate(plate, plate)
    # the section must carry the plate it includes: μ = 20 is 15.7 kg/m, this plate 25.1 kg/m
    heavy = FlexiblePlate(beams("clamped_le", 2), plate_mass_from_ratio(32.0), 1.0)
    with pytest.raises(ValueError, match=r"mu = 20.0.*does not carry the plate"):
        CoupledSectionPlate(section, heavy)
    CoupledSectionPlate(section, heavy, plate_rigid_mass="added")
    # a mode that is a rigid motion (φ = 1, a heave) makes M singular when the plate is all the section
    bare = SectionParameters(mu=20.0, a=-0.5, x_alpha=0.5, r_alpha2=7 / 12, omega_h=0.5)   # the plate's inertia
    bare_section = TypicalSection(bare, 4.0)
    poly = FlexiblePlate([{"kind": "polynomial", "n": 0}], plate_mass_from_ratio(20.0), 1.0)
    with pytest.raises(ValueError, match="not positive definite"):
        CoupledSectionPlate(bare_section, poly)
    CoupledSectionPlate(bare_section, FlexiblePlate(beams("clamped_le", 2), plate_mass_from_ratio(20.0), 1.0))
    with pytest.raises(ValueError, match="model = 'three_way'"):
        section_plate(section, plate, model="three_way")
    with pytest.raises(ValueError, match="one_way"):
        section_plate(section, plate, model="one_way", plate_rigid_mass="added")
    assert isinstance(section_plate(section, plate), CoupledSectionPlate)
