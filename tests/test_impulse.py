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
