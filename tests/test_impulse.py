"""The vortex-impulse force (ldvm_cosim.aero.impulse): the steady limit, and its refusal of a managed wake."""

import math

import numpy as np
import pytest

from ldvm_cosim import AeroSolver, BodyState, SolverConfig, WakeManagement
from ldvm_cosim.aero.impulse import impulse_force, vorticity_moments


def _run(config, n_steps, alpha):
    solver = AeroSolver(config)
    body = BodyState(alpha=alpha)
    solver.reset(body)
    moments, loads = [], []
    for _ in range(n_steps):
        before = solver.wake
        loads.append(solver.step(body, config.dt))
        moments.append(vorticity_moments(solver, before, loads[-1], config.dt, alpha))
    return solver, np.array(moments).T, loads


def test_a_plate_at_rest_in_a_stream_approaches_the_steady_lift_through_the_impulse():
    """After a sudden start at α = 0.05 rad, −d/dt ΣΓX tends to U Γ_b (the starting vortex recedes at
    U): at t = 30 c/U, Wagner's 2πα Φ(s = 60) within 2 %, and the pressure lift within 0.2 %."""
    dt = 0.05
    solver, (gx, gz), loads = _run(SolverConfig(dt=dt), 600, 0.05)
    f_x, f_z = impulse_force(gx, gz, dt)
    cl_impulse = f_z[-1] / 0.5
    s = 2.0 * 599 * dt  # semichords travelled at the impulse's step
    wagner = 1.0 - 0.165 * math.exp(-0.0455 * s) - 0.335 * math.exp(-0.3 * s)
    assert cl_impulse == pytest.approx(2 * math.pi * 0.05 * wagner, rel=0.02)
    assert cl_impulse == pytest.approx(loads[-2].cl, rel=2e-3)
    assert abs(f_x[-1]) < 0.02 * abs(f_z[-1])


def test_a_managed_wake_is_refused_by_name():
    config = SolverConfig(dt=0.05, wake=WakeManagement(remove_beyond=2.0))
    with pytest.raises(ValueError, match="far-wake management"):
        _run(config, 200, 0.05)


def test_the_lev_loads_ripple_at_10_to_30_times_the_motion_frequency_is_in_the_impulse_too():
    """With LEVs (the reference kinematics, LESP_crit 0.19, dt 0.015, 140 nodes, cycles 2–3), the
    share of the lift's variance between 10 and 30 times the motion frequency is the same, within
    15 %, whether the lift comes from the pressure (filtered by (1, 2, 1)/4, as the impulse's central
    difference filters) or from the vortex impulse: that ripple is the vortices' own motion, not the
    pressure evaluation's (docs/formulation.md §12). Measured here: 0.106 % and 0.100 % (501 LEVs).
    Can fail: any part of the band that came from the pressure evaluation (the rates Ȧ_n, the
    leading-edge term) would be missing from the impulse lift."""
    from ldvm_cosim.analysis import high_frequency_fraction
    from ldvm_cosim.validation.lev import case_kinematics

    kin = case_kinematics("reference")
    motion, period, dt = kin.motion(), 2 * math.pi / kin.omega, 0.015
    config = SolverConfig(pivot=1 / 3, lesp_crit=0.19, dt=dt, n_nodes=140, n_fourier=70)
    solver = AeroSolver(config)
    solver.reset(motion(0.0))
    per = int(round(period / dt))
    cl, moments, n_lev = [], [], 0
    for k in range(3 * per):
        before, body = solver.wake, motion((k + 1) * dt)
        loads = solver.step(body, dt)
        n_lev += bool(loads.lev_shed)
        cl.append(loads.cl)
        moments.append(vorticity_moments(solver, before, loads, dt, body.alpha))
    _, f_z = impulse_force(*np.array(moments).T, dt)
    window = slice(per - 1, None)
    pressure = np.convolve(cl, [0.25, 0.5, 0.25], "valid")[window]
    impulse = f_z[window] / 0.5

    def band(y):
        return high_frequency_fraction(y, dt, period, 10.0) - high_frequency_fraction(y, dt, period, 30.0)

    assert n_lev > 50  # LEVs are shed
    assert band(pressure) > 5e-4  # the ripple is there
    assert band(impulse) == pytest.approx(band(pressure), rel=0.15)
