"""The leading-edge term of the pressure integral, dΓ_LE/dt.

The potential jump across the camber line just aft of the leading edge is Γ_LE, the circulation
that has left the plate through the leading edge (``docs/formulation.md``, "Loads"). These tests
check the two consequences of that term:

* moving circulation from the bound sheet into a vortex at the leading edge is not a pressure
  impulse on the plate (:func:`test_transfer_to_a_vortex_at_the_leading_edge_is_no_pressure_impulse`);
* in a run that sheds leading-edge vortices, the pressure-integral force agrees with the force from
  the rate of change of the impulse of all the vorticity, bound and free
  (:func:`test_pressure_force_matches_vortex_impulse_force_with_lev_shedding`).

Conventions are the solver's: x downstream, z up, inertial frame fixed to the undisturbed fluid,
circulation clockwise positive, non-dimensional c = U = ρ = 1.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from ldvm_cosim import AeroSolver, BodyState, SolverConfig
from ldvm_cosim.aero.chord import ChordGrid
from ldvm_cosim.aero.config import Scheme
from ldvm_cosim.aero.impulse import impulse_force, vorticity_moments
from ldvm_cosim.aero.kernels import induced_velocity
from ldvm_cosim.aero.loads import pressure_loads
from ldvm_cosim.motion import anderson


# ------------------------------------------------------------------------------------------ helpers
def leading_edge_vortex_coefficients(gap: float, n_fourier: int, chord: float = 1.0, u_ref: float = 1.0) -> np.ndarray:
    """A_0…A_M per unit circulation of a point vortex on the chord line, ``gap`` ahead of the leading edge.

    On a flat plate the vortex (clockwise positive) induces the normal velocity
    w = −Γ / (2π (x + ε)) at chord station x, so the bound sheet must induce W = −w. With
    x = c(1 − cos θ)/2, b = 1 + 2ε/c, s = √(b² − 1) and q = b − s, the integral
    ∫_0^π cos nθ / (b − cos θ) dθ = π qⁿ / s gives, exactly,

        A_0 = −1 / (π U c s),     A_n = 2 qⁿ / (π U c s)   (n ≥ 1).

    Parameters
    ----------
    gap : float
        Distance ε of the vortex ahead of the leading edge [length].
    n_fourier : int
        Highest coefficient index M.
    chord, u_ref : float
        c and U.

    Returns
    -------
    numpy.ndarray
        The M + 1 coefficients for Γ = 1.
    """
    b = 1.0 + 2.0 * gap / chord
    s = math.sqrt(b * b - 1.0)
    q = b - s
    n = np.arange(n_fourier + 1)
    a = 2.0 * q**n / (math.pi * u_ref * chord * s)
    a[0] = -1.0 / (math.pi * u_ref * chord * s)
    return a


def impulsive_normal_force(grid, a_after, a_dot, gamma_le_dot, alpha, pivot=0.25):
    """The part of Cn that the rates carry: Cn(A, Ȧ, Γ̇_LE) − Cn(A, 0, 0) (the quasi-steady part removed)."""
    v_t = np.full(grid.theta_q.size, math.cos(alpha))  # U cos α: the vortex on the chord line adds no u_t
    zeros = np.zeros_like(v_t)
    with_rates = pressure_loads(grid, a_after, a_dot, gamma_le_dot, v_t, zeros, zeros, alpha, 1.0, 1.0, pivot)
    no_rates = pressure_loads(grid, a_after, np.zeros_like(a_dot), 0.0, v_t, zeros, zeros, alpha, 1.0, 1.0, pivot)
    return with_rates.cn - no_rates.cn


def run_with_impulse(lev_pressure_correction: bool, n_steps: int = 450, dt: float = 0.015, core: float | None = None):
    """Heave and pitch of the LEV convergence case (h0/c = 0.75, θ0 = 38.1°, ψ = 75°, St = 0.355, pivot
    c/3, LESP_crit = 0.11), with the loads and the vorticity moments of every step.

    Parameters
    ----------
    lev_pressure_correction : bool
        Whether the pressure integral includes the Γ_LE term.
    n_steps, dt : int, float
        Number and size of the steps.
    core : float or None
        If given, every core radius (``core_radius``, ``plate_core_lev``, ``plate_core_tev_max``)
        in chords; None: the defaults (0.02).

    Returns
    -------
    t, alpha, cn, cl, shed, gx, gz, period : numpy arrays (per step) and the motion's period.
    """
    kin = anderson(0.75, math.radians(38.1), math.radians(75.0), 0.355, reading="pitch_amplitude", strouhal_basis="heave")
    motion = kin.motion()
    if core is None:
        scheme = Scheme(lev_pressure_correction=lev_pressure_correction)
        config = SolverConfig(pivot=1.0 / 3.0, lesp_crit=0.11, dt=dt, scheme=scheme)
    else:
        scheme = Scheme(lev_pressure_correction=lev_pressure_correction, plate_core_lev=core, plate_core_tev_max=core)
        config = SolverConfig(pivot=1.0 / 3.0, lesp_crit=0.11, dt=dt, scheme=scheme, core_radius=core)
    solver = AeroSolver(config)
    solver.reset(motion(0.0))
    rows = []
    previous = solver.wake
    for n in range(1, n_steps + 1):
        body = motion(n * dt)
        loads = solver.step(body, dt)
        gx, gz = vorticity_moments(solver, previous, loads, dt, body.alpha)
        rows.append((loads.time, body.alpha, loads.cn, loads.cl, float(loads.lev_shed), gx, gz))
        previous = solver.wake
    return (*np.array(rows).T, 2.0 * math.pi / kin.omega)


# ------------------------------------------------------------------------------------------ tests
def test_leading_edge_vortex_coefficients_match_the_solver_projection():
    """The closed-form A_n of a vortex ahead of the LE are what the solver's own projection gives
    (at a gap the chord nodes resolve), so the next test speaks of the solver's A_n and signs."""
    grid = ChordGrid(70, 35)
    gap = 0.1
    x_nodes = grid.xc.copy()
    ux, uz = induced_velocity(x_nodes, np.zeros_like(x_nodes), np.array([-gap]), np.array([0.0]),
                              np.ones(1), np.zeros(1))
    a_solver = -(grid.project_nodes @ uz)  # W = −w on a flat plate at α = 0, U = 1
    np.testing.assert_allclose(a_solver, leading_edge_vortex_coefficients(gap, 35), rtol=0, atol=1e-12)


@pytest.mark.parametrize("gap", [1e-2, 1e-4])
def test_transfer_to_a_vortex_at_the_leading_edge_is_no_pressure_impulse(gap):
    """Circulation ΔΓ moved in one step from the bound sheet into a vortex at the leading edge is not
    a pressure impulse on the plate; without the Γ_LE term it is one of ρcΔΓ/dt.

    Before the step: a flat plate in steady flow at α = 0.1 (A_0 = sin α, no wake). During it, a
    vortex ΔΓ appears a gap ε ahead of the leading edge on the chord line and the sheet responds
    (A → A + ΔΓ a_ε, :func:`leading_edge_vortex_coefficients`); nothing else changes (no TEV, no
    other motion). The rates over the step are Ȧ = ΔΓ a_ε/dt and Γ̇_LE = ΔΓ/dt (backward Euler;
    BDF2 would scale both by 3/2 and change none of the ratios below).

    As ε → 0 the sheet's response concentrates at the leading edge with total −ΔΓ (in the circle
    plane the vortex and its image coincide), so the potential jump aft of the LE, ∫_0^x γ + Γ_LE,
    keeps its value and the force has no 1/dt part. At finite ε a fraction

        r(ε) = √(ε/(c + ε)) + (s − 2ε/c)²/(4s)   (s as in :func:`leading_edge_vortex_coefficients`)

    of ΔΓ is not taken from the LE region (the sheet's total changes by −(1 − √(ε/(c + ε)))ΔΓ only,
    and part of the change is spread over the chord), and the impulsive normal force is exactly r·J
    with J = 2ΔΓ/(U²c dt), the Cn of ρcΔΓ/dt.
    Without the term it is (r − 1)·J: the full impulse. The test checks both, and that r → 0 like
    √ε. Deterministic; the pressure integral is called directly (< 1 s after compilation).
    """
    grid = ChordGrid(70, 35)
    alpha, dt, d_gamma = 0.1, 0.015, 0.05
    a_before = np.zeros(36)
    a_before[0] = math.sin(alpha)
    a_unit = leading_edge_vortex_coefficients(gap, 35)
    a_after = a_before + d_gamma * a_unit
    a_dot = d_gamma * a_unit / dt
    full_impulse = 2.0 * d_gamma / dt  # Cn of ρ c ΔΓ / dt over ½ρU²c

    jump_with_term = impulsive_normal_force(grid, a_after, a_dot, d_gamma / dt, alpha)
    jump_without_term = impulsive_normal_force(grid, a_after, a_dot, 0.0, alpha)

    b = 1.0 + 2.0 * gap
    s = math.sqrt(b * b - 1.0)
    r = math.sqrt(gap / (1.0 + gap)) + (s - 2.0 * gap) ** 2 / (4.0 * s)
    assert jump_with_term == pytest.approx(r * full_impulse, rel=1e-9)
    assert jump_without_term == pytest.approx((r - 1.0) * full_impulse, rel=1e-9)
    assert jump_with_term - jump_without_term == pytest.approx(full_impulse, rel=1e-12)
    # the LE vortex is "at" the leading edge: the residual is the √ε of the finite gap
    assert abs(jump_with_term) < 1.6 * math.sqrt(gap) * full_impulse
    if gap <= 1e-4:
        assert abs(jump_with_term) < 0.02 * abs(jump_without_term)


def test_pressure_force_matches_vortex_impulse_force_with_lev_shedding():
    """In an LEV-shedding run the pressure-integral loads agree with the vortex-impulse force.

    Impulse. With ω = Γ ê_y (clockwise circulation in the x–z view is positive about ê_y = ê_z × ê_x)
    the impulse of all the vorticity, per span, is I = ρ Σ Γ_k r_k × ê_y = ρ Σ Γ_k (−z_k, x_k), the sum
    running over the free vortices and the bound sheet (γ dx on the chord). The fluid is at rest at
    infinity, the plate has no volume and the total circulation is zero (Kelvin), so the force on the
    plate is F = −dI/dt (Wu 1981): F_x = ρ d/dt Σ Γ z, F_z = −ρ d/dt Σ Γ x. Lift is F_z, the normal force
    F·n with n = (sin α, cos α). dI/dt is the central difference of the moments
    (:func:`ldvm_cosim.aero.impulse.vorticity_moments`) over two steps.

    Comparison. The pressure integral takes dA_n/dt by BDF2 and so passes on the step-to-step
    (odd–even) alternation that LEV shedding gives the Fourier coefficients; the central
    difference of I cancels that mode exactly. The pressure loads are therefore filtered with
    (1, 2, 1)/4 (zero gain at the alternation's frequency, second order, no time shift) before the
    comparison, over the window from one period (t = T = 4.23) to the end (t = 6.75, 168 steps, 57
    of them shedding an LEV).

    Measured (this comparison printed instead of asserted, dt = 0.015, N = 70): RMS difference
    0.0090 in Cn and 0.0076 in Cl, largest 0.043 and 0.040, against an RMS Cn of 0.86 and a largest
    |Cn| of 1.4. At dt = 0.0075 the RMS difference is 0.0096: it does not come from the time
    discretisation of the two derivatives (both second order), and it changes with the cores (0.022
    with all cores at 0.01c, 0.013 at 0.04c, 0.009 at the default 0.02c). It is the model's own
    inconsistency: the plate sees a free vortex through one core (point TEVs near the TE, 0.02c LEVs),
    the vortices see the plate through 69 lumped panel vortices with 0.02c cores, whereas the impulse
    counts the continuous sheet; LEVs passing close to the plate make the difference. Tolerance:
    RMS ≤ 0.03 and largest ≤ 0.15 (about 3.5 % and 10 % of the loads), three times the measured
    values, because LEV-shedding runs amplify round-off (different BLAS or CPUs change the vortex
    paths, not the agreement's size).

    Can fail: without the Γ_LE term (``Scheme(lev_pressure_correction=False)``) the same comparison
    gives an RMS difference of 1.86 and a largest of 4.6 in Cn (each LEV of strength Γ_l adds
    2Γ_l/(U²c dt) to Cn in the step that sheds it); the last assertions check that.
    """
    t, alpha, cn, cl, shed, gx, gz, period = run_with_impulse(lev_pressure_correction=True)
    dt = t[1] - t[0]
    q_c = 0.5  # ½ρU²c, non-dimensional
    f_x, f_z = impulse_force(gx, gz, dt)
    a_mid = alpha[1:-1]
    cn_impulse = (f_x * np.sin(a_mid) + f_z * np.cos(a_mid)) / q_c
    cl_impulse = f_z / q_c
    smooth = np.array([0.25, 0.5, 0.25])
    cn_pressure = np.convolve(cn, smooth, mode="valid")
    cl_pressure = np.convolve(cl, smooth, mode="valid")
    window = t[1:-1] > period
    assert np.count_nonzero(shed[1:-1][window]) >= 30  # the window is LEV-shedding flow

    def rms(v):
        return float(np.sqrt(np.mean(v**2)))

    d_cn = (cn_pressure - cn_impulse)[window]
    d_cl = (cl_pressure - cl_impulse)[window]
    assert rms(cn_impulse[window]) > 0.5  # the loads are not small
    assert rms(d_cn) < 0.03, rms(d_cn)
    assert rms(d_cl) < 0.03, rms(d_cl)
    assert np.max(np.abs(d_cn)) < 0.15
    assert np.max(np.abs(d_cl)) < 0.15

    # the same comparison without the leading-edge term fails by far
    t0, alpha0, cn0, _, _, gx0, gz0, _ = run_with_impulse(lev_pressure_correction=False)
    f_x0, f_z0 = impulse_force(gx0, gz0, dt)
    cn_impulse0 = (f_x0 * np.sin(alpha0[1:-1]) + f_z0 * np.cos(alpha0[1:-1])) / q_c
    d_cn0 = (np.convolve(cn0, smooth, mode="valid") - cn_impulse0)[t0[1:-1] > period]
    assert rms(d_cn0) > 10 * 0.03
