"""Two regularisations of the LEV sheet: amalgamation and core spreading.

Amalgamation (``Scheme.lev_merge_tolerance``): each LEV merges into its predecessor of the same sign when Spalart's criterion holds, with the
distance measured from the leading edge; the merged LEV keeps the circulation and its first moment.
Core spreading (``Scheme.core_spreading`` = ν_eff/(U c)): a free vortex's core, as a source of the
free vortices' convection, grows as r_c² = r_0² + 4 ν_eff · age.

Both are off by default; that the default is unchanged to the bit is tests/test_substep.py's stored step
references (a managed LEV-shedding case among them).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from ldvm_cosim import AeroSolver, SolverConfig
from ldvm_cosim.aero.config import Scheme, WakeManagement
from ldvm_cosim.aero.substep import Params, free_core4
from ldvm_cosim.aero.wake_management import manage
from ldvm_cosim.motion import anderson

TEV, LEV = 0, 1


def _random_wake(n=300, seed=3):
    rng = np.random.default_rng(seed)
    x = np.linspace(-0.2, 8.0, n)
    z = 0.3 * rng.standard_normal(n)
    g = np.where((np.arange(n) // 15) % 2 == 0, 1.0, -1.0) * (0.001 + 0.02 * rng.random(n))
    kind = np.where(rng.random(n) < 0.4, LEV, TEV).astype(np.int8)
    vx, vz = rng.standard_normal(n), rng.standard_normal(n)
    return x, z, g, kind, np.arange(n, dtype=float), vx, vz


def _manage(wake, merge_on=False, lev_on=False, lev_tol=1e-2):
    x, z, g, kind, birth, vx, vz = wake
    return manage(x, z, g, kind, birth, vx, vz, 1.0, 0.0, False, 0.0, merge_on, 3.0, 1e-3, 1.0,
                  lev_on, lev_tol, 0.0, 0.05)


def test_amalgamation_keeps_the_levs_circulation_and_first_moment_and_leaves_the_tevs():
    w0 = _random_wake()
    x, z, g, kind, birth, vx, vz, removed, changed, was, now = _manage(w0, lev_on=True)
    assert changed and removed == 0.0
    assert (kind == LEV).sum() < (w0[3] == LEV).sum()          # LEVs were merged, near the LE too
    assert (kind[x < 1.0] == LEV).sum() < (w0[3][w0[0] < 1.0] == LEV).sum()
    t0, t1 = w0[3] == TEV, kind == TEV
    for a in range(3):  # the TEVs are untouched: far-wake merging is off
        assert np.array_equal(w0[a][t0], (x, z, g)[a][t1])
    for sgn in (1.0, -1.0):
        a = (w0[3] == LEV) & (np.sign(w0[2]) == sgn)
        b = (kind == LEV) & (np.sign(g) == sgn)
        assert g[b].sum() == pytest.approx(w0[2][a].sum(), rel=1e-12)
        assert (g[b] * x[b]).sum() == pytest.approx((w0[2][a] * w0[0][a]).sum(), rel=1e-12)
        assert (g[b] * z[b]).sum() == pytest.approx((w0[2][a] * w0[1][a]).sum(), rel=1e-10, abs=1e-14)
    # what the plate sees of the merge: the wake after = before − was + now, in Γ and in Γ·x
    assert g.sum() == pytest.approx(w0[2].sum() - was[2].sum() + now[2].sum(), rel=1e-12)
    assert (g * x).sum() == pytest.approx((w0[2] * w0[0]).sum() - (was[2] * was[0]).sum() + (now[2] * now[0]).sum(),
                                          rel=1e-12)


def test_a_tighter_tolerance_merges_fewer_levs():
    w0 = _random_wake()
    counts = [(_manage(w0, lev_on=True, lev_tol=tol)[3] == LEV).sum() for tol in (1e-2, 1e-3, 1e-4)]
    assert counts[0] < counts[1] < counts[2] <= (w0[3] == LEV).sum()


def test_with_amalgamation_off_far_wake_merging_is_unchanged():
    """The per-kind merge pass gives the far-wake merge of both kinds as one setting did."""
    w0 = _random_wake()
    ref = _manage(w0, merge_on=True)
    x, z, g, kind = ref[:4]
    assert len(x) < len(w0[0]) and np.all(np.isin(np.flatnonzero(w0[0] <= 4.0), np.arange(len(x))))
    far = w0[0] - 1.0 > 3.0
    assert np.array_equal(x[: (~far).sum()], w0[0][~far])  # nothing within 3c of the TE moves
    # amalgamation on as well: the TEVs merge as before, the LEVs by their own rule
    both = _manage(w0, merge_on=True, lev_on=True)
    assert np.array_equal(both[0][both[3] == TEV], x[kind == TEV])


def _heavy_run(scheme: Scheme, steps: int = 300):
    kin = anderson(0.75, math.radians(38.1), math.radians(75.0), 0.355, reading="pitch_amplitude",
                   strouhal_basis="heave")
    motion = kin.motion()
    solver = AeroSolver(SolverConfig(pivot=1 / 3, lesp_crit=0.11, scheme=scheme))
    solver.reset(motion(0.0))
    out = []
    for k in range(steps):
        loads = solver.step(motion((k + 1) * 0.015), 0.015)
        scale = max(np.abs(solver.wake.gamma).max(), abs(loads.gamma_bound))
        assert abs(solver.kelvin_residual()) <= 1e-12 * scale
        out.append((loads.cl, loads.cd, loads.cm))
    return solver, np.array(out)


def test_amalgamated_run_keeps_kelvin_exact_with_far_fewer_levs():
    plain, loads_plain = _heavy_run(Scheme())
    merged, loads_merged = _heavy_run(Scheme(lev_merge_tolerance=1e-3))
    assert plain.wake.n_lev > 50
    assert merged.wake.n_lev < plain.wake.n_lev / 4
    assert merged.wake.n_tev == plain.wake.n_tev
    assert np.all(np.isfinite(loads_merged))
    # the same flow, regularised: the cycle's lift differs by a few percent of its range, not more
    rms = np.sqrt(np.mean((loads_merged[:, 0] - loads_plain[:, 0]) ** 2))
    assert rms < 0.2 * np.ptp(loads_plain[:, 0])


@pytest.mark.parametrize("bad", [0.0, -1e-3, math.inf, math.nan, "1e-3"])
def test_a_bad_tolerance_is_refused_by_name(bad):
    with pytest.raises(ValueError, match="Scheme.lev_merge_tolerance"):
        SolverConfig(scheme=Scheme(lev_merge_tolerance=bad))


def test_far_wake_settings_still_validate_alongside():
    cfg = SolverConfig(scheme=Scheme(lev_merge_tolerance=1e-3), wake=WakeManagement(merge_beyond=3.0))
    assert cfg.scheme.lev_merge_tolerance == 1e-3


def test_spreading_cores_grow_as_a_diffusing_core():
    solver = AeroSolver(SolverConfig(core_radius=0.02, scheme=Scheme(core_spreading=1e-3)))
    p = Params(*solver._params)
    birth = np.array([2.0, 1.5, 0.0, 2.5])  # the last is born after t: no growth
    c4 = free_core4(p, birth, 2.0)
    r2 = np.sqrt(c4)
    assert r2[0] == pytest.approx(0.02 ** 2, rel=1e-12)
    assert r2[1] == pytest.approx(0.02 ** 2 + 4e-3 * 0.5, rel=1e-12)
    assert r2[2] == pytest.approx(0.02 ** 2 + 4e-3 * 2.0, rel=1e-12)
    assert r2[3] == pytest.approx(0.02 ** 2, rel=1e-12)
    off = Params(*AeroSolver(SolverConfig(core_radius=0.02))._params)
    assert np.array_equal(free_core4(off, birth, 2.0), np.full(4, off.core4))


def test_a_run_with_spreading_cores_keeps_kelvin_exact_and_moves_the_wake():
    plain, loads_plain = _heavy_run(Scheme(), 200)
    spread, loads_spread = _heavy_run(Scheme(core_spreading=1e-3), 200)
    assert np.all(np.isfinite(loads_spread))
    assert not np.array_equal(plain.wake.x, spread.wake.x)
    rms = np.sqrt(np.mean((loads_spread[:, 0] - loads_plain[:, 0]) ** 2))
    assert 0 < rms < 0.2 * np.ptp(loads_plain[:, 0])


@pytest.mark.parametrize("bad", [-1e-3, math.inf, math.nan])
def test_a_bad_spreading_is_refused_by_name(bad):
    with pytest.raises(ValueError, match="Scheme.core_spreading"):
        SolverConfig(scheme=Scheme(core_spreading=bad))


def test_spreading_cores_are_refused_with_the_fast_summation():
    with pytest.raises(ValueError, match="fast_summation.*core_spreading"):
        SolverConfig(fast_summation=100, scheme=Scheme(core_spreading=1e-3))


def test_a_case_file_sets_the_scheme_fields_in_a_table():
    from ldvm_cosim.case import parse_case

    text = ('[solver]\nlesp_crit = 0.11\n[solver.scheme]\nlev_merge_tolerance = 1e-4\ncore_spreading = 1e-3\n'
            '[motion]\nkind = "anderson"\nh0 = 0.75\nalpha0_deg = 15.0\nstrouhal = 0.27\n[run]\ncycles = 1\n')
    case = parse_case(text)
    assert case.config.scheme.lev_merge_tolerance == 1e-4 and case.config.scheme.core_spreading == 1e-3
    assert case.config.scheme.convection == "ab2"  # the rest as the convergent default
    with pytest.raises(ValueError, match=r"\[solver.scheme\]: unknown keys \['lev_merge'\]"):
        parse_case(text.replace("lev_merge_tolerance", "lev_merge"))
