"""Induction kernels (against plain numpy; bitwise independent of the thread count) and far-wake
management (Kelvin exact, first moment of circulation kept, count bounded)."""

import math

import numba
import numpy as np
import pytest

from ldvm_cosim import AeroSolver, SolverConfig, WakeManagement
from ldvm_cosim.aero.kernels import induced_velocity, induced_velocity_numpy, self_induced_velocity
from ldvm_cosim.motion import anderson
from ldvm_cosim.aero.wake import Wake
from ldvm_cosim.aero.wake_management import manage_wake


def cloud(n, seed=0):
    rng = np.random.default_rng(seed)
    return rng.random(n) * 20, rng.standard_normal(n), rng.standard_normal(n) * 0.01


@pytest.mark.parametrize("n", [7, 300, 2500])
def test_kernels_match_numpy(n):
    x, z, g = cloud(n)
    c4 = np.where(np.arange(n) % 3 == 0, 0.0, 0.02**4)
    tx, tz = x[::2] + 0.01, z[::2]
    u, w = induced_velocity(tx, tz, x, z, g, c4)
    ur, wr = induced_velocity_numpy(tx, tz, x, z, g, c4)
    assert np.max(np.abs(u - ur)) <= 1e-12 * np.max(np.abs(ur))
    assert np.max(np.abs(w - wr)) <= 1e-12 * np.max(np.abs(wr))
    su, sw = self_induced_velocity(x, z, g, 0.02**4)
    ur, wr = induced_velocity_numpy(x, z, x, z, g, np.full(n, 0.02**4))
    assert np.max(np.abs(su - ur)) <= 1e-12 * np.max(np.abs(ur))
    assert np.max(np.abs(sw - wr)) <= 1e-12 * np.max(np.abs(wr))


def test_kernels_are_bitwise_independent_of_thread_count():
    x, z, g = cloud(3000, seed=3)
    c4 = np.full(x.size, 0.02**4)
    before = numba.get_num_threads()
    out = {}
    try:
        for t in sorted({1, numba.config.NUMBA_NUM_THREADS}):
            numba.set_num_threads(t)
            out[t] = (induced_velocity(x, z, x, z, g, c4), self_induced_velocity(x, z, g, 0.02**4))
    finally:
        numba.set_num_threads(before)
    ref = out[1]
    for t, r in out.items():
        for a, b in zip(r, ref):
            assert np.array_equal(a[0], b[0]) and np.array_equal(a[1], b[1]), t


def test_point_vortex_velocity_sign_convention():
    """A clockwise (positive) vortex at the origin moves the fluid to its right (+x) above it."""
    u, w = induced_velocity(np.array([0.0, 1.0]), np.array([1.0, 0.0]), np.zeros(1), np.zeros(1),
                            np.ones(1), np.zeros(1))
    assert u[0] == pytest.approx(1 / (2 * math.pi)) and w[0] == pytest.approx(0.0)
    assert w[1] == pytest.approx(-1 / (2 * math.pi)) and u[1] == pytest.approx(0.0)


def test_merging_keeps_circulation_and_first_moment():
    n = 400
    rng = np.random.default_rng(5)
    x = np.linspace(0, 40, n)
    z = 0.1 * rng.standard_normal(n)
    g = np.where((np.arange(n) // 20) % 2 == 0, 1.0, -1.0) * (0.001 + 0.01 * rng.random(n))
    kind = np.where(rng.random(n) < 0.3, 1, 0).astype(np.int8)
    nan = np.full(n, np.nan)
    w0 = Wake(x, z, g, kind, np.arange(n, dtype=float), nan, nan)
    w1, removed = manage_wake(w0, 0.0, 0.0, WakeManagement(merge_beyond=5.0, merge_tolerance=1e-2), 1.0, 1.0)
    assert removed == 0.0 and len(w1) < len(w0)
    for k in (0, 1):
        for sgn in (1, -1):
            a = (w0.kind == k) & (np.sign(w0.gamma) == sgn)
            b = (w1.kind == k) & (np.sign(w1.gamma) == sgn)
            assert w1.gamma[b].sum() == pytest.approx(w0.gamma[a].sum(), rel=1e-12)
            assert (w1.gamma[b] * w1.x[b]).sum() == pytest.approx((w0.gamma[a] * w0.x[a]).sum(), rel=1e-12)
            assert (w1.gamma[b] * w1.z[b]).sum() == pytest.approx((w0.gamma[a] * w0.z[a]).sum(), rel=1e-10, abs=1e-14)
    near = w0.x <= 5.0
    assert np.array_equal(w1.x[w1.x <= 5.0], w0.x[near])  # nothing near the foil is touched


def test_managed_run_keeps_kelvin_exact_and_bounds_the_wake():
    kin = anderson(0.75, math.radians(38.1), math.radians(75), 0.355, reading="pitch_amplitude", strouhal_basis="heave")
    m = kin.motion()
    cfg = SolverConfig(pivot=1 / 3, lesp_crit=0.11, wake=WakeManagement(remove_beyond=6.0, merge_beyond=2.0,
                                                                        merge_tolerance=1e-3))
    s = AeroSolver(cfg)
    s.reset(m(0.0))
    counts = []
    for k in range(1, 1500):
        loads = s.step(m(k * 0.015), 0.015)
        scale = max(np.abs(s.wake.gamma).max(), abs(s.gamma_removed), abs(loads.gamma_bound))
        assert abs(s.kelvin_residual()) <= 1e-12 * scale
        counts.append(len(s.wake))
    assert s.gamma_removed != 0.0
    assert max(counts[1000:]) < 1.3 * max(counts[500:1000])  # bounded, not growing with time
    assert max(counts) < 1500


def test_fast_summation_matches_direct_summation():
    from ldvm_cosim.aero.fastsum import fmm_self_induced_velocity

    rng = np.random.default_rng(7)
    n = 6000
    s = rng.random(n) * 30
    x = s + 0.05 * rng.standard_normal(n)
    z = 0.5 * np.sin(s) + 0.05 * rng.standard_normal(n)
    g = 0.01 * rng.standard_normal(n)
    ud, wd = self_induced_velocity(x, z, g, 0.02**4)
    u, w = fmm_self_induced_velocity(x, z, g, 0.02)
    scale = max(np.abs(ud).max(), np.abs(wd).max())
    assert max(np.abs(u - ud).max(), np.abs(w - wd).max()) <= 1e-6 * scale


def test_solver_with_fast_summation_tracks_the_direct_one():
    kin = anderson(0.75, math.radians(38.1), math.radians(75), 0.355, reading="pitch_amplitude", strouhal_basis="heave")
    m = kin.motion()
    a = AeroSolver(SolverConfig(pivot=1 / 3, lesp_crit=0.11))
    b = AeroSolver(SolverConfig(pivot=1 / 3, lesp_crit=0.11, fast_summation=50))
    for s in (a, b):
        s.reset(m(0.0))
    for k in range(1, 120):
        la, lb = a.step(m(k * 0.015), 0.015), b.step(m(k * 0.015), 0.015)
    assert len(b.wake) > 50
    assert abs(la.cl - lb.cl) <= 1e-6 * max(1.0, abs(la.cl))


def test_kernels_do_not_depend_on_memory_alignment():
    """Same values in arrays at different addresses (offset by one element) give the same bits."""
    x, z, g = cloud(1500, seed=11)

    def shifted(a, k):
        buf = np.empty(a.size + 8)
        out = buf[k : k + a.size]
        out[:] = a
        return out

    ref = self_induced_velocity(x, z, g, 0.02**4)
    ref2 = induced_velocity(x, z, x, z, g, np.full(x.size, 0.02**4))
    for k in (1, 2, 3):
        xs, zs, gs = shifted(x, k), shifted(z, k), shifted(g, k)
        got = self_induced_velocity(xs, zs, gs, 0.02**4)
        got2 = induced_velocity(xs, zs, xs, zs, gs, shifted(np.full(x.size, 0.02**4), k))
        assert np.array_equal(got[0], ref[0]) and np.array_equal(got[1], ref[1]), k
        assert np.array_equal(got2[0], ref2[0]) and np.array_equal(got2[1], ref2[1]), k


def _host_has_avx512f() -> bool:
    import llvmlite.binding as llvm

    return "+avx512f" in llvm.get_host_cpu_features().flatten().split(",")


def test_kernel_asks_for_the_widest_vectors():
    """The block kernel carries the 512-bit vector preference into LLVM, and its machine code uses
    512-bit registers exactly when the CPU has AVX-512 (compiled afresh: cached code has no text)."""
    from ldvm_cosim.aero import kernels

    fresh = numba.njit(fastmath=kernels._FASTMATH, error_model="numpy")(kernels._block.py_func)
    x, z, g = cloud(64)
    fresh(x, z, x, z, g, np.full(64, 0.02**4), np.empty(64), np.empty(64))
    (ir,) = fresh.inspect_llvm().values()
    (asm,) = fresh.inspect_asm().values()
    assert kernels.WIDE_VECTORS_ATTRIBUTE in ir
    assert ("zmm" in asm) == _host_has_avx512f()



def test_far_wake_management_leaves_the_loads_of_an_lev_shedding_foil_within_half_a_percent():
    """The long-run criterion on the benchmark's moderate long-run case (benchmarks/sections/long_run.py, LONG_CASES):
    over 3,000 steps the managed run's Cl is within 0.5 % RMS (relative to the RMS of Cl) of the
    unmanaged run. The case sheds LEVs on about a quarter of its steps, and its Cl is reproducible
    under round-off (a 1e-12 rad change of the pitch angle moves it by far less than the criterion),
    so the comparison measures the management and not round-off."""
    from dataclasses import replace

    from ldvm_cosim.simulate import simulate

    motion = anderson(0.75, math.radians(30.0), math.radians(90.0), 0.30, reading="pitch_amplitude", strouhal_basis="heave").motion()
    cfg = SolverConfig(pivot=1 / 3, lesp_crit=0.15, dt=0.015)
    n = 3000
    exact = simulate(cfg, motion, n_steps=n)
    managed = simulate(cfg.replace(wake=WakeManagement(remove_beyond=20.0, merge_beyond=6.0, merge_tolerance=1e-4)),
                       motion, n_steps=n)
    perturbed = simulate(cfg, lambda t: replace(motion(t), alpha=motion(t).alpha + 1e-12), n_steps=n)
    cl = np.asarray(exact["cl"])

    def rel_rms(h):
        return float(np.sqrt(np.mean((np.asarray(h["cl"]) - cl) ** 2) / np.mean(cl**2)))

    assert np.mean(np.asarray(exact["lev_shed"], dtype=float)) > 0.2  # an LEV-shedding case
    n_free = lambda h: h["n_tev"][-1] + h["n_lev"][-1]  # noqa: E731
    assert n_free(managed) < 0.5 * n_free(exact)  # the management did act
    assert rel_rms(perturbed) < 1e-3  # the round-off floor is well below the criterion
    assert 0.0 < rel_rms(managed) <= 5e-3
