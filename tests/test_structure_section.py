"""The time-domain typical section: scaling and signs, Newmark integration, springs, explicit state."""

import math
from dataclasses import replace

import numpy as np
import pytest
from scipy.linalg import expm

from ldvm_cosim import BodyState, SolverConfig
from ldvm_cosim.structure import SectionParameters, Spring, TypicalSection, speed_index_to_omega_alpha

NACA685 = SectionParameters.from_kappa(0.25, a=-0.4, x_alpha=0.2, r_alpha2=0.25, omega_h=0.25, c=0.6,
                                       x_beta=0.0, r_beta2=0.0012, omega_beta=0.25 * math.sqrt(1.5))
LPW = SectionParameters(mu=100.0, a=-0.5, x_alpha=0.25, r_alpha2=0.25, omega_h=0.2)


def exact_free_response(sec: TypicalSection, x0, v0, t):
    """Linear free response by the matrix exponential of the first-order system."""
    n = sec.ndof
    minv = np.linalg.inv(sec.mass_matrix)
    a = np.zeros((2 * n, 2 * n))
    a[:n, n:] = np.eye(n)
    a[n:, :n] = -minv @ sec.stiffness_matrix
    a[n:, n:] = -minv @ sec.damping_matrix
    z = expm(a * t) @ np.concatenate([x0, v0])
    return z[:n], z[n:]


def run_free(sec, dt, n, loads=None):
    out = []
    q = np.zeros(sec.ndof) if loads is None else loads
    for _ in range(n):
        sec.step(q, dt)
        out.append(sec.displacement)
    return np.array(out)


# ------------------------------------------------------------------ scaling, signs, matrices


def test_dimensional_matrices_match_the_section_properties_with_heave_up():
    chord, u, rho, ustar = 0.3, 40.0, 1.2, 2.5
    sec = TypicalSection(NACA685, ustar, chord=chord, u_ref=u, rho=rho)
    b = chord / 2
    wa = u / (b * ustar)
    assert sec.omega_alpha == pytest.approx(wa, rel=1e-14)
    assert speed_index_to_omega_alpha(ustar, chord, u) == pytest.approx(wa, rel=1e-14)
    d = NACA685.dimensional(b, wa, rho)
    m = sec.mass_matrix
    assert m[0, 0] == pytest.approx(d.mass)
    assert m[0, 1] == pytest.approx(-d.static_moment_alpha)       # heave up: S_α coupling flips sign
    assert m[0, 2] == pytest.approx(-d.static_moment_beta)
    assert m[1, 1] == pytest.approx(d.inertia_alpha)
    assert m[2, 2] == pytest.approx(d.inertia_beta)
    assert m[1, 2] == pytest.approx(d.inertia_beta + (NACA685.c - NACA685.a) * b * d.static_moment_beta)
    k = sec.stiffness_matrix
    assert np.allclose(np.diag(k), [d.stiffness_h, d.stiffness_alpha, d.stiffness_beta], rtol=1e-13)
    assert sec.load_scale == pytest.approx([0.5 * rho * u * u * chord, 0.5 * rho * u * u * chord**2,
                                            0.5 * rho * u * u * chord**2])


def test_static_deflection_signs_lift_up_moment_nose_up():
    """A constant lift lifts the section (h > 0); a nose-up moment pitches it nose up."""
    sec = TypicalSection(replace(LPW, zeta_h=0.5, zeta_alpha=0.5), 3.0)
    q = np.array([0.2, 0.01])
    run_free(sec, 0.2, 3000, loads=q)
    x_static = np.linalg.solve(sec.stiffness_matrix, q)
    assert sec.displacement == pytest.approx(x_static, rel=1e-8)
    assert x_static[0] > 0 and x_static[1] > 0
    body = sec.body_state()
    assert body.h == pytest.approx(x_static[0]) and body.alpha == pytest.approx(x_static[1])
    assert body.beta == 0.0 and body.h_dot == pytest.approx(0.0, abs=1e-9)


def test_loads_object_is_read_as_lift_moment_hinge_moment():
    sec = TypicalSection(NACA685, 1.0)

    class L:
        lift, moment, hinge_moment = 1.0, 2.0, 3.0

    assert sec.generalised_force(L()) == pytest.approx([1.0, 2.0, 3.0])
    two = TypicalSection(LPW, 1.0)
    assert two.generalised_force(L()) == pytest.approx([1.0, 2.0])


# ------------------------------------------------------------------ integration


def test_average_acceleration_frequency_and_energy_of_an_uncoupled_pitch_oscillator():
    """x_α = 0: pure pitch at ω_α. The trapezoidal rule's discrete frequency is 2 atan(ω dt/2)/dt
    and it conserves the energy of a linear undamped system exactly."""
    p = SectionParameters(mu=10.0, a=0.0, x_alpha=0.0, r_alpha2=0.25, omega_h=0.5)
    sec = TypicalSection(p, 2.0, initial=BodyState(alpha=0.1))
    wa = sec.omega_alpha
    dt = 0.3
    e0 = sec.energy()
    x = run_free(sec, dt, 400)
    assert sec.energy() == pytest.approx(e0, rel=1e-12)
    w_num = 2.0 * math.atan(wa * dt / 2.0) / dt
    t = dt * np.arange(1, 401)
    assert x[:, 1] == pytest.approx(0.1 * np.cos(w_num * t), abs=1e-12)
    assert np.max(np.abs(x[:, 0])) < 1e-14


def test_newmark_is_second_order_on_the_coupled_free_response():
    sec0 = TypicalSection(NACA685, 0.8, initial=BodyState(alpha=0.05, h=0.01, beta_dot=0.02))
    x0, v0 = sec0.displacement, sec0.velocity
    t_end = 20.0
    exact, _ = exact_free_response(sec0, x0, v0, t_end)
    errs = []
    for n in (400, 800, 1600):
        sec = TypicalSection(NACA685, 0.8, initial=BodyState(alpha=0.05, h=0.01, beta_dot=0.02))
        run_free(sec, t_end / n, n)
        errs.append(np.max(np.abs(sec.displacement - exact)))
    assert errs[0] / errs[1] == pytest.approx(4.0, rel=0.05)
    assert errs[1] / errs[2] == pytest.approx(4.0, rel=0.05)


def test_damped_response_matches_the_exact_solution():
    p = replace(NACA685, zeta_h=0.05, zeta_alpha=0.02, zeta_beta=0.1)
    sec = TypicalSection(p, 1.2, initial=BodyState(alpha=0.02))
    x0, v0 = sec.displacement, sec.velocity
    n, dt = 4000, 0.005
    run_free(sec, dt, n)
    exact, vel = exact_free_response(sec, x0, v0, n * dt)
    # second order: 1.8e-6 here, 4.4e-7 at half the step (the flap mode is the fastest)
    assert sec.displacement == pytest.approx(exact, abs=2e-4 * 0.02)
    assert sec.velocity == pytest.approx(vel, abs=2e-3 * 0.02)


# ------------------------------------------------------------------ springs


def test_cubic_stiffening_static_deflection():
    kappa = 40.0
    p = replace(LPW, zeta_h=0.7, zeta_alpha=0.7)
    sec = TypicalSection(p, 3.0, springs={"alpha": Spring(cubic=kappa)})
    moment = 0.5 * sec.stiffness_matrix[1, 1]  # linear deflection would be 0.5 rad
    run_free(sec, 0.2, 3000, loads=np.array([0.0, moment]))
    # equilibrium, with the heave coupling absent in statics (K diagonal): α + κα³ = 0.5
    a = sec.displacement[1]
    assert a + kappa * a**3 == pytest.approx(0.5, rel=1e-9)
    assert sec.newton_iterations >= 1


def test_freeplay_no_stiffness_inside_the_gap_and_offset_beyond():
    delta = 0.02
    p = replace(LPW, zeta_h=0.7, zeta_alpha=0.7)
    sec = TypicalSection(p, 3.0, springs=[Spring(), Spring(freeplay=delta)])
    moment = 0.05 * sec.stiffness_matrix[1, 1]
    run_free(sec, 0.2, 3000, loads=np.array([0.0, moment]))
    assert sec.displacement[1] == pytest.approx(delta + 0.05, rel=1e-9)
    # a gentle push inside the gap: the pitch spring carries nothing, the section turns freely
    free = TypicalSection(SectionParameters(mu=10.0, a=0.0, x_alpha=0.0, r_alpha2=0.25, omega_h=0.5), 2.0,
                          springs=[Spring(), Spring(freeplay=delta)], initial=BodyState(alpha_dot=1e-4))
    run_free(free, 0.1, 50)
    assert free.displacement[1] == pytest.approx(50 * 0.1 * 1e-4, rel=1e-9)
    assert free.velocity[1] == pytest.approx(1e-4, rel=1e-9)


def test_freeplay_oscillation_crosses_the_kinks_with_bounded_energy():
    delta = 0.01
    p = SectionParameters(mu=10.0, a=0.0, x_alpha=0.1, r_alpha2=0.25, omega_h=0.5)
    sec = TypicalSection(p, 2.0, springs=[Spring(freeplay=0.002), Spring(freeplay=delta, cubic=5.0)],
                         initial=BodyState(alpha=0.05))
    e0 = sec.energy()
    x = run_free(sec, 0.05, 2000)
    assert abs(sec.energy() / e0 - 1.0) < 0.02
    assert np.max(x[:, 1]) > delta and np.min(x[:, 1]) < -delta


# ------------------------------------------------------------------ state and errors


def test_state_roundtrip_is_bitwise_and_refuses_another_section():
    sec = TypicalSection(NACA685, 0.9, springs={"alpha": Spring(cubic=3.0)}, initial=BodyState(alpha=0.1))
    loads = np.array([0.01, -0.002, 0.0003])
    run_free(sec, 0.05, 30, loads)
    blob = sec.get_state()
    a = run_free(sec, 0.05, 40, loads)
    sec.set_state(blob)
    assert sec.get_state() == blob
    b = run_free(sec, 0.05, 40, loads)
    assert np.array_equal(a, b)
    other = TypicalSection(NACA685, 1.0)
    with pytest.raises(ValueError, match="different section"):
        other.set_state(blob)


def test_set_loads_replaces_the_force_acting_now():
    sec = TypicalSection(LPW, 3.0)
    sec.set_loads(np.array([1.0, 0.5]))
    assert sec.force == pytest.approx([1.0, 0.5])
    assert sec.acceleration == pytest.approx(np.linalg.solve(sec.mass_matrix, [1.0, 0.5]))


@pytest.mark.parametrize("kwargs, match", [
    (dict(speed_index=-1.0), "speed index"),
    (dict(speed_index=1.0, omega_alpha=2.0), "exactly one"),
    (dict(speed_index=1.0, chord=0.0), "chord"),
    (dict(speed_index=1.0, springs={"gamma": Spring()}), "unknown degrees of freedom"),
    (dict(speed_index=1.0, newmark=(0.4, 0.25)), "unconditional stability"),
])
def test_bad_construction_is_refused_naming_the_parameter(kwargs, match):
    with pytest.raises(ValueError, match=match):
        TypicalSection(LPW, **kwargs)


def test_bad_spring_and_bad_steps_are_refused():
    with pytest.raises(ValueError, match="Spring.cubic"):
        Spring(cubic=-1.0)
    with pytest.raises(ValueError, match="freeplay"):
        Spring(freeplay=math.nan)
    sec = TypicalSection(LPW, 3.0, initial=BodyState(alpha=0.1))
    blob = sec.get_state()
    with pytest.raises(ValueError, match="dt"):
        sec.step(np.zeros(2), 0.0)
    with pytest.raises(ValueError, match="not finite"):
        sec.step(np.array([math.nan, 0.0]), 0.1)
    with pytest.raises(ValueError, match="2 components"):
        sec.step(np.zeros(3), 0.1)
    assert sec.get_state() == blob
    with pytest.raises(ValueError, match="no flap"):
        sec.reset(BodyState(beta=0.1))


def test_for_aerofoil_checks_pivot_and_hinge():
    ok = SolverConfig(pivot=0.3, hinge=0.8)
    sec = TypicalSection.for_aerofoil(NACA685, ok, 1.0)
    assert sec.semichord == 0.5
    with pytest.raises(ValueError, match="pivot"):
        TypicalSection.for_aerofoil(NACA685, SolverConfig(pivot=0.25, hinge=0.8), 1.0)
    with pytest.raises(ValueError, match="hinge"):
        TypicalSection.for_aerofoil(NACA685, SolverConfig(pivot=0.3, hinge=0.75), 1.0)
    with pytest.raises(ValueError, match="flap"):
        TypicalSection.for_aerofoil(NACA685, SolverConfig(pivot=0.3), 1.0)
