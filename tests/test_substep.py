"""The compiled sub-step (ldvm_cosim/substep.py) against the numpy formulation it replaced, bit for
bit, and its numpy-order pieces (pairwise sum, numpy's fourth power) on their own."""

import sys
from pathlib import Path

import numpy as np
import pytest

from ldvm_cosim import AeroSolver
from ldvm_cosim.substep import POW4, _fourth_power
from ldvm_cosim.summation import pairwise_sum

DATA = Path(__file__).parent / "data"
sys.path.insert(0, str(DATA))
from step_cases import CASES, FIELDS, motion as MOTION  # noqa: E402


@pytest.mark.parametrize("name", sorted(CASES))
def test_compiled_substep_reproduces_the_numpy_formulation_bit_for_bit(name):
    """Loads of every step, the final wake and the Fourier coefficients equal those the numpy
    formulation of the step computed (tests/data/step_reference.npz, made at commit 49c083e): flat
    plate with LEVs and far-wake management, the closed-form loads, a cambered foil with a flap and
    sub-steps, and fast summation."""
    ref = np.load(DATA / "step_reference.npz")
    cfg, n, dt = CASES[name]
    s = AeroSolver(cfg)
    rows = []
    for k in range(1, n + 1):
        loads = s.step(MOTION(k * dt), dt)
        rows.append([getattr(loads, f) for f in FIELDS] + [loads.n_tev, loads.n_lev])
    np.testing.assert_array_equal(np.array(rows, dtype=float), ref[f"{name}/loads"])
    for f in ("x", "z", "gamma", "birth", "vx", "vz"):
        np.testing.assert_array_equal(getattr(s.wake, f), ref[f"{name}/wake_{f}"], err_msg=f)
    np.testing.assert_array_equal(s.fourier, ref[f"{name}/fourier"])
    assert ref[f"{name}/loads"][:, -1].max() > 0  # every case sheds LEVs


def test_pairwise_sum_is_numpys_sum():
    rng = np.random.default_rng(7)
    for n in [*range(0, 300), 511, 1000, 1939, 4097, 100_000]:
        a = rng.standard_normal(n) * 10.0 ** rng.integers(-6, 6, n)
        assert pairwise_sum(a) == np.sum(a), n


def test_fourth_power_is_numpys():
    """The plate cores' r⁴ as numpy computes ``r ** 4`` (numpy's vectorised pow rounds differently
    from the C library's pow, which numba would call: on this project's machine 5 % of these values
    differ in the last bit)."""
    rng = np.random.default_rng(8)
    r = np.concatenate([rng.random(5000) * 0.05, 10.0 ** rng.uniform(-8, 1, 2000)])
    np.testing.assert_array_equal(_fourth_power(r, POW4), r**4)
    assert _fourth_power(r[:1].copy(), POW4)[0] == (r[:1] ** 4)[0]
    assert _fourth_power(np.empty(0), POW4).shape == (0,)


def test_cache_is_warm_once_a_step_has_run():
    """simulate()'s progress bar says "compiling the solver" while numba's cache lacks the sub-step."""
    from ldvm_cosim import BodyState, SolverConfig
    from ldvm_cosim.substep import cache_is_warm

    AeroSolver(SolverConfig()).step(BodyState(alpha=0.01, alpha_dot=0.0, h=0.0, h_dot=0.0, beta=0.0, beta_dot=0.0),
                                     0.015)
    assert cache_is_warm()


def test_a_fresh_process_with_the_cache_warm_runs_the_parallel_pass():
    """The parallel wake pass called from inside the cached sub-step: a fresh interpreter that loads
    everything from numba's cache (this process has compiled it) steps past the parallel threshold
    (about 200 vortices) and ends normally."""
    import subprocess

    code = ("import math\n"
            "from ldvm_cosim import AeroSolver, BodyState, SolverConfig\n"
            "s = AeroSolver(SolverConfig(lesp_crit=0.15))\n"
            "for k in range(1, 301):\n"
            "    t = 0.015 * k\n"
            "    s.step(BodyState(alpha=0.3 * math.sin(t), alpha_dot=0.3 * math.cos(t), h=0.0, h_dot=0.0,"
            " beta=0.0, beta_dot=0.0), 0.015)\n"
            "print(len(s.wake))\n")
    AeroSolver().step(MOTION(0.015), 0.015)  # the cache is warm
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=300)
    assert out.returncode == 0, (out.returncode, out.stderr[-2000:])
    assert int(out.stdout.split()[-1]) > 300  # past the parallel threshold (about 200 vortices)


def test_the_compiled_step_is_compiled_once_whatever_the_callers_types():
    """Ints or float32 in the body state, a flap or none, LEVs, far-wake management, the closed
    forms, sub-steps, a restored state: the solver hands numba one set of types, so the compiled
    sub-step has one specialisation. (With numba 0.68, a second specialisation compiled by a later
    process left the cache in a state that crashed the process after it.)"""
    from ldvm_cosim import BodyState, SolverConfig, WakeManagement, kernels, substep

    configs = (SolverConfig(lesp_crit=0.1, u_ref=1), SolverConfig(hinge=0.75, lesp_crit=0.1, foil="NACA2412"),
               SolverConfig(scheme="classic", wake=WakeManagement(remove_beyond=0.3, merge_beyond=0.1)))
    states = (BodyState(alpha=0, alpha_dot=1, h=0, h_dot=0, beta=0, beta_dot=0),
              BodyState(alpha=np.float32(0.2), alpha_dot=np.float64(0.1), h=1, h_dot=np.float32(0.5),
                        beta=np.float32(0.1), beta_dot=0, u=1),
              BodyState(alpha=0.3, alpha_dot=0.0, h=0.0, h_dot=0.0, beta=0.0, beta_dot=0.0))
    for cfg in configs:
        s = AeroSolver(cfg)
        for k, b in enumerate(states * 4, start=1):
            s.step(b, 0.03 if k % 3 == 0 else 0.015)
            if k == 5:
                s.set_state(s.get_state())
    kernels.induced_velocity(np.ones(3, dtype=np.float32), [0.0, 1.0, 2.0], np.ones(2)[::1], np.zeros(2),
                             np.ones(2), np.full(2, 1e-8))
    assert len(substep.solve.signatures) == 1, substep.solve.signatures
    assert len(substep.convect.signatures) == 1, substep.convect.signatures
    assert len(kernels.induce.signatures) == 1, kernels.induce.signatures
