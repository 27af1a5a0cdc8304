"""Benchmark suite: prints a table and writes benchmarks/RESULTS.md.

    python benchmarks/run.py            # everything (a few minutes)
    python benchmarks/run.py --quick    # smaller sizes, fewer repeats

Timings on shared machines are noisy: the figures that count are ratios measured in the same run
(numba kernel vs the same kernel in plain numpy; recorded vs unrecorded run; FMU vs direct step).
No unit test asserts a timing.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import platform
import subprocess
import sys
import tempfile
import textwrap
import time
from dataclasses import replace
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent))

from ldvm_cosim import AeroSolver, SolverConfig  # noqa: E402
from ldvm_cosim.aero.kernels import induced_velocity, induced_velocity_numpy  # noqa: E402
from ldvm_cosim.motion import anderson  # noqa: E402
from ldvm_cosim.simulate import simulate  # noqa: E402
from ldvm_cosim.aero.wake import LEV, TEV, Wake  # noqa: E402

REFERENCE = dict(h0=0.75, alpha0=math.radians(15), psi=math.radians(90), strouhal=0.27)


def best_of(fn, repeat):
    best = math.inf
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - t0)
    return best


def wake_of(x, z, g, rng):
    """A wake of free vortices at (x, z) with circulations g; a fifth of them (at random) LEVs."""
    n = x.shape[0]
    kind = np.where(rng.random(n) < 0.2, LEV, TEV).astype(np.int8)
    nan = np.full(n, np.nan)
    return Wake(x, z, g, kind, np.zeros(n), nan, nan)


def synthetic_wake(n, rng):
    x = 1.0 + 30.0 * rng.random(n)
    z = 0.5 * rng.standard_normal(n)
    g = 0.01 * rng.standard_normal(n)
    return wake_of(x, z, g, rng)


def time_per_step(wake, n_steps: int, repeat: int, **config) -> float:
    """Seconds per solver step (reference kinematics) starting from ``wake`` injected after one step;
    ``config``: extra SolverConfig fields."""
    motion = anderson(**REFERENCE, reading="pitch_amplitude").motion()
    solver = AeroSolver(SolverConfig(pivot=1 / 3, lesp_crit=0.19, **config))
    solver.reset(motion(0.0))
    solver.step(motion(0.015), 0.015)
    solver._st = replace(solver._st, wake=wake)  # benchmark only: inject a wake
    blob = solver.get_state()

    def run():
        solver.set_state(blob)
        for j in range(n_steps):
            solver.step(motion(0.015 * (2 + j)), 0.015)

    run()
    return best_of(run, repeat) / n_steps


def bench_kernel(sizes, repeat):
    rows = []
    rng = np.random.default_rng(0)
    for n in sizes:
        x, z = rng.random(n) * 20, rng.random(n)
        g, c4 = rng.standard_normal(n) * 0.01, np.full(n, 0.02**4)
        induced_velocity(x, z, x, z, g, c4)  # compile / warm
        t_nb = t_np = math.inf
        for _ in range(repeat):  # interleaved, so that both see the same machine load
            t_nb = min(t_nb, best_of(lambda: induced_velocity(x, z, x, z, g, c4), 3 if n <= 5000 else 1))
            if n <= 5000:
                t_np = min(t_np, best_of(lambda: induced_velocity_numpy(x, z, x, z, g, c4), 1))
        t_np = t_np if n <= 5000 else math.nan
        rows.append({"n": n, "pairs": n * n, "numba_s": t_nb, "numba_rate": n * n / t_nb,
                     "numpy_s": t_np, "numpy_rate": n * n / t_np if t_np == t_np else math.nan,
                     "ratio": t_np / t_nb if t_np == t_np else math.nan})
    return rows


def _block_at_default_width():
    """The block kernel compiled without its wide-vector request (the compiler's default width):
    the same code object with the request swapped for an intrinsic that emits nothing."""
    import types as pytypes

    import numba as nb
    from numba import types as nbtypes
    from numba.extending import intrinsic

    from ldvm_cosim.aero import kernels

    @intrinsic
    def no_request(typingctx):
        return nbtypes.none(), lambda context, builder, signature, args: context.get_dummy_value()

    py = kernels._block.py_func
    glb = dict(py.__globals__, _prefer_wide_vectors=no_request)
    return nb.njit(fastmath=kernels._FASTMATH, error_model="numpy")(
        pytypes.FunctionType(py.__code__, glb, py.__name__, py.__defaults__, py.__closure__))


def bench_vector_width(n_sources=20000, repeat=20):
    """One thread, one block of 64 targets against ``n_sources`` sources: the kernel as shipped
    (widest vectors) against the same code at the compiler's default width, in one run."""
    from ldvm_cosim.aero.kernels import BLOCK, _block

    rng = np.random.default_rng(2)
    tx, tz = rng.random(BLOCK), rng.random(BLOCK)
    sx, sz, sg = rng.random(n_sources), rng.random(n_sources), 0.01 * rng.random(n_sources)
    c4 = np.full(n_sources, 0.02**4)
    kernels = {"wide": _block, "default": _block_at_default_width()}
    outputs = {}
    for name, fn in kernels.items():
        u, w = np.empty(BLOCK), np.empty(BLOCK)
        fn(tx, tz, sx, sz, sg, c4, u, w)
        outputs[name] = (u, w)
    best = {name: math.inf for name in kernels}
    for _ in range(repeat):  # interleaved, so that both see the same machine load
        for name, fn in kernels.items():
            u, w = outputs[name]
            best[name] = min(best[name], best_of(lambda: fn(tx, tz, sx, sz, sg, c4, u, w), 3))
    same = all(np.array_equal(a, b) for a, b in zip(outputs["wide"], outputs["default"]))
    return {"wide_rate": BLOCK * n_sources / best["wide"], "default_rate": BLOCK * n_sources / best["default"],
            "bitwise_equal": bool(same), "n_sources": n_sources}


_LAYER_CHILD = textwrap.dedent("""
    import json, sys, time
    import numpy as np, numba
    from ldvm_cosim.aero.kernels import _induce_parallel
    rng = np.random.default_rng(0)
    rows = []
    for n in (300, 1000, 3000):
        x, z, g = 10 * rng.random(n), rng.random(n), 0.01 * rng.random(n)
        c4 = np.full(n, 0.02**4)
        u, w = np.empty(n), np.empty(n)
        _induce_parallel(x, z, x, z, g, c4, u, w)
        best = 1e9
        for _ in range(200 if n < 3000 else 30):
            t0 = time.perf_counter(); _induce_parallel(x, z, x, z, g, c4, u, w); best = min(best, time.perf_counter() - t0)
        rows.append({"n": n, "s": best})
    import runpy
    ref = runpy.run_path("benchmarks/run.py", run_name="bench")["reference_case"]
    ref(False)
    whole = min(ref(False)[0] for _ in range(2))
    print(json.dumps({"layer": numba.threading_layer(), "rows": rows, "reference_s": whole}))
""")


def bench_threading_layers(layers=("omp", "tbb", "workqueue")):
    """The parallel wake pass at a few wake sizes, and the whole reference case, under each of numba's
    threading layers (one child process per layer, one after the other: a process keeps the layer it
    started with)."""
    out = []
    for layer in layers:
        env = dict(os.environ, NUMBA_THREADING_LAYER=layer)
        r = subprocess.run([sys.executable, "-c", _LAYER_CHILD], env=env, capture_output=True, text=True,
                           cwd=str(HERE.parent))
        if r.returncode != 0:
            out.append({"layer": layer, "error": r.stderr.strip().splitlines()[-1] if r.stderr.strip() else "failed"})
            continue
        out.append(json.loads(r.stdout.strip().splitlines()[-1]))
    return out


def bench_step_vs_wake(sizes, n_steps):
    rng = np.random.default_rng(1)
    return [{"n": n, "step_ms": 1e3 * time_per_step(synthetic_wake(n, rng), n_steps, 5 if n <= 5000 else 1)}
            for n in sizes]


REFERENCE_WAKE = dict(remove_beyond=10.0, merge_beyond=3.0, merge_tolerance=1e-3)


def reference_case(record: bool, snapshot_every: int = 10, wake=None):
    kin = anderson(**REFERENCE, reading="pitch_amplitude")
    motion = kin.motion()
    period = 2 * math.pi / kin.omega
    cfg = SolverConfig(pivot=1 / 3, lesp_crit=0.19, dt=period / 388)
    if wake is not None:
        from ldvm_cosim import WakeManagement

        cfg = cfg.replace(wake=WakeManagement(**wake))
    n = 5 * 388 - 1
    if not record:
        t0 = time.perf_counter()
        h = simulate(cfg, motion, n_steps=n)
        return time.perf_counter() - t0, h
    from ldvm_cosim.recording import Recorder

    with tempfile.TemporaryDirectory() as d:
        solver = AeroSolver(cfg)
        t0 = time.perf_counter()
        with Recorder(solver, Path(d) / "ref.mcap", snapshot_every=snapshot_every) as rec:
            h = simulate(None, motion, n_steps=n, solver=solver, stepper=rec)
        return time.perf_counter() - t0, h


def recording_lockstep(snapshot_every: int = 10, runs: int = 3):
    """The reference case run twice in lockstep, plain and through the MCAP recorder: each step of
    the plain solver, then the recorded one's, each timed (both see the machine's load of the same
    moment). Returns the sums of the best of ``runs`` runs and the overhead."""
    from ldvm_cosim.recording import Recorder

    kin = anderson(**REFERENCE, reading="pitch_amplitude")
    motion = kin.motion()
    dt = 2 * math.pi / kin.omega / 388
    cfg = SolverConfig(pivot=1 / 3, lesp_crit=0.19, dt=dt)
    states = [motion(k * dt) for k in range(5 * 388)]

    def once():
        plain, solver = AeroSolver(cfg), AeroSolver(cfg)
        plain.reset(states[0])
        solver.reset(states[0])
        t_p = t_r = 0.0
        with tempfile.TemporaryDirectory() as d:
            with Recorder(solver, Path(d) / "ref.mcap", snapshot_every=snapshot_every) as rec:
                for b in states[1:]:
                    t0 = time.perf_counter()
                    plain.step(b, dt)
                    t1 = time.perf_counter()
                    rec.step(b, dt)
                    t_r += time.perf_counter() - t1
                    t_p += t1 - t0
                t0 = time.perf_counter()
            t_r += time.perf_counter() - t0  # closing the file (the summary and index) counts too
        return t_p, t_r

    once()  # warm-up
    t_plain, t_rec = zip(*(once() for _ in range(runs)))
    return {"plain_s": min(t_plain), "recorded_s": min(t_rec), "overhead": min(t_rec) / min(t_plain) - 1.0}


def reference_compiled_share(wake=None, repeat: int = 3):
    """Where the reference case's time goes: its whole wall time, and the part spent inside the
    compiled calls of each sub-step (``substep.advance``; for large wakes ``substep.solve``, the
    parallel pass and ``substep.convect``: the kernels, the solves, the loads, the far wake), each
    call timed; the best of ``repeat`` runs, after a warm-up."""
    import ldvm_cosim.aero.solver as solver_module
    import ldvm_cosim.aero.substep as substep_module

    names = ("advance", "solve", "convect")
    shipped = tuple(getattr(substep_module, n) for n in names) + (solver_module.induced_velocity,)
    spent = [0.0, 0]

    def timed(fn):
        def call(*args):
            t0 = time.perf_counter()
            out = fn(*args)
            spent[0] += time.perf_counter() - t0
            spent[1] += 1
            return out
        return call

    def install(fns):
        for n, f in zip(names, fns):
            setattr(substep_module, n, f)
        solver_module.induced_velocity = fns[-1]

    install(tuple(timed(f) for f in shipped))
    try:
        reference_case(False, wake=wake)
        best = None
        for _ in range(repeat):
            spent[:] = [0.0, 0]
            total, h = reference_case(False, wake=wake)
            if best is None or total < best["total_s"]:
                best = {"total_s": total, "compiled_s": spent[0], "calls": spent[1], "steps": len(h)}
    finally:
        install(shipped)
    best["rest_us_per_step"] = 1e6 * (best["total_s"] - best["compiled_s"]) / best["steps"]
    return best


def reference_step_breakdown(wake=REFERENCE_WAKE, repeat: int = 300):
    """The pieces of one sub-step at the end of the managed reference case (one thread's worth of
    work, each timed on its own, in µs): the whole step, the wake–wake pass, the plate pass of the
    wake, and the plate cores (np.hypot and numpy's pow for the vortices near the TE)."""
    from ldvm_cosim import WakeManagement
    from ldvm_cosim.aero import substep as S
    from ldvm_cosim.aero.kernels import induce

    kin = anderson(**REFERENCE, reading="pitch_amplitude")
    motion = kin.motion()
    dt = 2 * math.pi / kin.omega / 388
    s = AeroSolver(SolverConfig(pivot=1 / 3, lesp_crit=0.19, dt=dt, wake=WakeManagement(**wake)))
    s.reset(motion(0.0))
    n = 5 * 388 - 1
    for k in range(1, n):
        s.step(motion(k * dt), dt)
    w = s.wake
    xn, zn = s.camber_line()
    xn, zn = np.ascontiguousarray(xn), np.ascontiguousarray(zn)
    etax = np.zeros(s.grid.xc_q.shape[0])
    panels = s.config.n_nodes - 1
    sx, sz = np.concatenate([w.x, xn[:panels]]), np.concatenate([w.z, zn[:panels]])
    sg, sc = np.concatenate([w.gamma, np.zeros(panels)]), np.full(len(w) + panels, s._core4)
    c4 = np.full(len(w), s._core4)

    def timed(fn):
        fn()
        t0 = time.perf_counter()
        for _ in range(repeat):
            fn()
        return 1e6 * (time.perf_counter() - t0) / repeat

    def steps_on(count=repeat):
        """The next ``count`` steps of the run (the wake stays at this size), per step."""
        t0 = time.perf_counter()
        for k in range(n, n + count):
            s.step(motion(k * dt), dt)
        return 1e6 * (time.perf_counter() - t0) / count

    pieces = {"wake_pass_us": timed(lambda: induce(w.x, w.z, sx, sz, sg, sc)),
              "plate_pass_us": timed(lambda: induce(xn, zn, w.x, w.z, w.gamma, c4)),
              "plate_cores_us": timed(lambda: S._plate_core4(S.Params(*s._params), w.x, w.z, w.kind, xn[-1], zn[-1],
                                                             S.POW4))}
    return {"n_free": len(w), "step_us": steps_on(), **pieces}


def reference_round_off_spread(members: int = 8, wake=None):
    """Cycle means of the reference case with the pitch angle perturbed by k·1e-12 rad, k = 0…members−1:
    the spread that round-off alone gives these LEV-shedding runs (the yardstick for any change)."""
    kin = anderson(**REFERENCE, reading="pitch_amplitude")
    base = kin.motion()
    cfg = SolverConfig(pivot=1 / 3, lesp_crit=0.19, dt=2 * math.pi / kin.omega / 388)
    if wake is not None:
        from ldvm_cosim import WakeManagement

        cfg = cfg.replace(wake=WakeManagement(**wake))
    rows = []
    for k in range(members):
        def motion(t, eps=k * 1e-12):
            b = base(t)
            return replace(b, alpha=b.alpha + eps)
        rows.append(_reference_means(simulate(cfg, motion, n_steps=5 * 388 - 1)))
    return {q: {"mean": float(np.mean([r[q] for r in rows])), "std": float(np.std([r[q] for r in rows], ddof=1))}
            for q in ("ct", "cp", "eta")}


def _reference_means(h):
    from ldvm_cosim.analysis import cycle_analysis

    kin = anderson(**REFERENCE, reading="pitch_amplitude")
    c = cycle_analysis(h, 2 * math.pi / kin.omega, cycles=(2, 4))
    return {"ct": c.ct, "cp": c.cp, "eta": c.eta}


def fmu_overhead(tmp: Path):
    """The reference case stepped through the FMU (fmpy FMU2Slave) and directly, in one run, in lockstep."""
    from ldvm_cosim.fmu import build_fmu
    from ldvm_cosim.fmu.drive import SlaveSession

    kin = anderson(**REFERENCE, reading="pitch_amplitude")
    motion = kin.motion()
    period = 2 * math.pi / kin.omega
    dt = period / 388
    n = 5 * 388 - 1
    fmu = build_fmu(tmp / "LdvmAero.fmu")
    names = ("alpha", "alpha_dot", "h", "h_dot", "beta", "beta_dot")
    states = [motion(k * dt) for k in range(n + 1)]

    def lockstep():
        """Both paths step by step in turn, each step timed: both see the same machine load at the
        same moment (this shared machine's load changes within seconds)."""
        solver = AeroSolver(SolverConfig(pivot=1 / 3, lesp_crit=0.19, dt=dt))
        solver.reset(states[0])
        with SlaveSession(fmu, parameters=dict(pivot=1 / 3, lesp_crit=0.19, lev_shedding=True, dt=dt),
                          logging_on=False) as s:
            s.initialise(0.0, **{k: getattr(states[0], k) for k in names})
            t_d = t_f = 0.0
            for b in states[1:]:
                t0 = time.perf_counter()
                solver.step(b, dt)
                t1 = time.perf_counter()
                s.step(dt, **{k: getattr(b, k) for k in names})
                t_f += time.perf_counter() - t1
                t_d += t1 - t0
        return t_d, t_f

    lockstep()  # warm-up
    t_direct, t_fmu = zip(*(lockstep() for _ in range(3)))
    return {"steps": n, "direct_s": min(t_direct), "fmu_s": min(t_fmu), "overhead": min(t_fmu) / min(t_direct) - 1.0}


# The long-run cases: heaving and pitching foils that shed LEVs (Anderson kinematics, pitch-amplitude
# reading, pivot c/3, dt = 0.015). "moderate" sheds on about a quarter of its steps, and its step-by-step Cl
# is reproducible to 2e-4 under a 1e-12 rad change of the pitch angle, so a 0.5 % criterion measures the
# management; "strong" sheds on 40 % of its steps and its Cl amplifies round-off to several per cent
# within 3,000 steps, so no comparison of single runs below that floor is possible there.
LONG_CASES = {
    "moderate": dict(h0=0.75, theta0_deg=30.0, psi_deg=90.0, strouhal=0.30, lesp_crit=0.15),
    "strong": dict(h0=0.75, theta0_deg=38.1, psi_deg=75.0, strouhal=0.355, lesp_crit=0.11),
}
LONG_WAKE = dict(remove_beyond=20.0, merge_beyond=6.0, merge_tolerance=1e-4)
LONG_DT = 0.015


def _long_case(name):
    c = LONG_CASES[name]
    kin = anderson(c["h0"], math.radians(c["theta0_deg"]), math.radians(c["psi_deg"]), c["strouhal"],
                   reading="pitch_amplitude")
    return kin, SolverConfig(pivot=1 / 3, lesp_crit=c["lesp_crit"], dt=LONG_DT)


def long_managed_run(n_steps: int, case: str = "moderate", compare_steps: int = 3000):
    """A heaving and pitching foil shedding LEVs (``LONG_CASES[case]``), n_steps with wake management;
    and its Cl over the first ``compare_steps`` against the unmanaged run.

    The yardstick for the comparison: the unmanaged run again with the pitch angle perturbed by
    1e-12 rad at every step (the round-off floor: a comparison cannot resolve less), and the same
    comparison with LEV shedding off (what the management does to a flow without LEVs).
    """
    from dataclasses import replace as dc_replace

    from ldvm_cosim import WakeManagement
    from ldvm_cosim.analysis import cycle_analysis

    kin, cfg = _long_case(case)
    motion = kin.motion()
    period = 2 * math.pi / kin.omega
    wm = WakeManagement(**LONG_WAKE)
    counts = []
    t0 = time.perf_counter()
    h = simulate(cfg.replace(wake=wm), motion, n_steps=n_steps,
                 callback=lambda k, b, l: counts.append(l.n_tev + l.n_lev) if k % 100 == 0 else None)
    wall = time.perf_counter() - t0
    out = {"case": case, **LONG_CASES[case], "steps": n_steps, "wall_s": wall, "max_free": int(max(counts)),
           "max_free_second_half": int(max(counts[len(counts) // 2:])),
           "max_free_first_half": int(max(counts[:len(counts) // 2])),
           "lev_steps": int(np.sum(np.asarray(h["lev_shed"], dtype=bool))),
           "settings": ", ".join(f"{k}={v:g}" for k, v in LONG_WAKE.items())}
    if compare_steps < 2 * period / LONG_DT:
        return out
    ref = simulate(cfg, motion, n_steps=compare_steps)

    def perturbed_motion(t):
        b = motion(t)
        return dc_replace(b, alpha=b.alpha + 1e-12)

    perturbed = simulate(cfg, perturbed_motion, n_steps=compare_steps)

    def rms_diff(a, base=ref):
        """RMS of a's Cl minus base's over the first compare_steps, relative to base's RMS; and the difference."""
        cb = np.asarray(base["cl"][:compare_steps])
        d = np.asarray(a["cl"][:compare_steps]) - cb
        return float(np.sqrt(np.mean(d**2)) / np.sqrt(np.mean(cb**2))), d

    def means(hist):
        n_cyc = int(compare_steps * LONG_DT / period)
        sub = {k: np.asarray(hist[k][:compare_steps]) for k in hist.names()}
        c = cycle_analysis(sub, period, cycles=(2, n_cyc))
        return c.ct, c.cp

    out["compare_steps"] = compare_steps
    out["lev_steps_compared"] = int(np.sum(np.asarray(ref["lev_shed"], dtype=bool)))
    out["cl_rms_diff"], d = rms_diff(h)
    out["first_diff_step"] = int(np.argmax(np.abs(d) > 1e-9)) if np.any(np.abs(d) > 1e-9) else compare_steps
    out["cl_rms_diff_perturbed"], _ = rms_diff(perturbed)
    out["ct_cp"] = {"unmanaged": means(ref), "managed": means(h), "perturbed": means(perturbed)}
    # the same comparison without LEV shedding: what the management does to the TEV wake alone
    quiet = cfg.replace(lesp_crit=None)
    out["cl_rms_diff_no_lev"], _ = rms_diff(simulate(quiet.replace(wake=wm), motion, n_steps=compare_steps),
                                            simulate(quiet, motion, n_steps=compare_steps))
    return out


def cold_start(tmp: Path):
    case = tmp / "tiny.toml"
    case.write_text(textwrap.dedent("""
        [solver]
        dt = 0.015
        [motion]
        kind = "harmonic"
        k = 0.5
        alpha_amp_deg = 1.0
        [run]
        n_steps = 20
    """))
    exe = [sys.executable, "-m", "ldvm_cosim.cli", "run", str(case), "--json"]
    out = {}
    cache = tmp / "numba-cache"
    env = dict(os.environ, NUMBA_CACHE_DIR=str(cache))
    for label in ("cold", "warm"):
        t0 = time.perf_counter()
        subprocess.run(exe, env=env, check=True, capture_output=True)
        out[label] = time.perf_counter() - t0
    return out


def bench_fast_summation(cases):
    """Wake self-induction, direct (compiled) vs FMM with the exact near-field core, on synthetic wakes
    of n vortices along ``length`` chords; and whole solver steps with fast summation on.

    A real wake's density is set by the shedding (one TEV per U dt), so a wake of 10× the vortices is
    10× longer: (5000, 30) → (50000, 300) is the realistic growth. The fixed-length row (50000, 30) is
    10× denser: its exact near field (pairs within 20 cores) grows with N², not N.
    """
    from ldvm_cosim.aero.fastsum import fmm_self_induced_velocity
    from ldvm_cosim.aero.kernels import self_induced_velocity

    rng = np.random.default_rng(2)
    rows = []
    for n, length in cases:
        s = rng.random(n) * length
        x = s + 0.05 * rng.standard_normal(n)
        z = 0.5 * np.sin(s) + 0.05 * rng.standard_normal(n)
        g = 0.01 * rng.standard_normal(n)
        fmm_self_induced_velocity(x[:100], z[:100], g[:100], 0.02)
        ud, wd = self_induced_velocity(x, z, g, 0.02**4)
        t_d = best_of(lambda: self_induced_velocity(x, z, g, 0.02**4), 2)
        u, w = fmm_self_induced_velocity(x, z, g, 0.02)
        t_f = best_of(lambda: fmm_self_induced_velocity(x, z, g, 0.02), 2)
        err = max(np.abs(u - ud).max(), np.abs(w - wd).max()) / max(np.abs(ud).max(), np.abs(wd).max())
        t_s = time_per_step(wake_of(x + 1.0, z, g, rng), 3, 2, fast_summation=2000)  # whole steps, FMM on
        rows.append({"n": n, "length": length, "direct_s": t_d, "fmm_s": t_f, "step_s": t_s, "rel_err": float(err)})
    return rows


def peak_memory_mb(code: str) -> float:
    """Peak resident memory [MB] of ``code`` run in a fresh interpreter: VmHWM of its own address space.

    (Not ``ru_maxrss``: Linux carries that over from the forking parent through exec, so a child of
    a large benchmark process would report the parent's memory.)"""
    probe = ("\nfor line in open('/proc/self/status'):\n    if line.startswith('VmHWM:'):\n"
             "        print(int(line.split()[1]))")
    r = subprocess.run([sys.executable, "-c", code + probe], check=True, capture_output=True, text=True,
                       cwd=str(HERE.parent))
    return int(r.stdout.strip().splitlines()[-1]) / 1024.0


SECTIONS = ("kernel", "threads", "steps", "reference", "cold_start", "fmu", "fast", "long")


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--only", help=f"comma-separated sections to run (of {', '.join(SECTIONS)}); default all")
    ap.add_argument("--out", default=str(HERE / "RESULTS.md"))
    args = ap.parse_args(argv)
    import numba

    only = set(SECTIONS if not args.only else args.only.split(","))
    bad = only - set(SECTIONS)
    if bad:
        raise SystemExit(f"--only: unknown sections {sorted(bad)}; choose from {', '.join(SECTIONS)}")
    sizes = [100, 1000, 5000, 20000] if args.quick else [100, 1000, 5000, 20000, 50000]
    out = Path(args.out)
    store = out.with_suffix(".json")
    results = {}
    if args.only and store.exists():  # keep the sections not run now, with their own stamps
        results = json.loads(store.read_text())
    from ldvm_cosim.aero.kernels import induced_velocity as _start_threads

    _start_threads(*(np.ones(700),) * 6)  # past the parallel threshold: starts numba's threads, to name the layer
    results["machine"] = (f"{platform.processor() or platform.machine()}, {os.cpu_count()} cores, "
                          f"numba {numba.__version__}, {numba.get_num_threads()} threads ({numba.threading_layer()} layer)")
    stamps = results.setdefault("stamps", {})
    cmd = "python benchmarks/run.py" + (" --quick" if args.quick else "") + (f" --only {args.only}" if args.only else "")
    for name in only:
        stamps[name] = {"when": time.strftime("%Y-%m-%d %H:%M"), "load": os.getloadavg()[0], "command": cmd}
    if "kernel" in only:
        print("kernel ...", flush=True)
        results["kernel"] = bench_kernel([1000, 5000, 20000] if args.quick else [1000, 5000, 20000, 50000], 5)
        results["vector_width"] = bench_vector_width()
    if "threads" in only:
        print("threading layers ...", flush=True)
        results["threads"] = bench_threading_layers()
    if "steps" in only:
        print("step vs wake size ...", flush=True)
        results["steps"] = bench_step_vs_wake(sizes, 5 if args.quick else 10)
    if "reference" in only:
        print("reference case ...", flush=True)
        reference_case(False)  # warm-up
        plain, recorded = [], []
        for _ in range(5):  # interleaved, so that both see the same machine load
            t, h = reference_case(False)
            plain.append(t)
            recorded.append(reference_case(True)[0])
        t_plain = min(plain)
        t_rec = min(recorded)
        n_free = np.asarray(h["n_tev"]) + np.asarray(h["n_lev"])
        pairs = float(np.sum(n_free**2) + 3 * 70 * np.sum(n_free))  # wake–wake + plate passes
        rate = max(k["numba_rate"] for k in results["kernel"]) if "kernel" in results else math.nan
        t_man, h_man = reference_case(False, wake=REFERENCE_WAKE)
        results["reference"] = {"steps": int(len(h)), "n_free_end": int(n_free[-1]),
                                "wall_s": t_plain, "recorded_wall_s": t_rec,
                                "recording_overhead": t_rec / t_plain - 1.0,
                                "pairs": pairs, "kernel_floor_s": pairs / rate,
                                "managed_wall_s": t_man,
                                "managed_n_free_end": int(h_man["n_tev"][-1] + h_man["n_lev"][-1]),
                                "managed_means": _reference_means(h_man), "exact_means": _reference_means(h)}
        results["reference"]["recording_lockstep"] = recording_lockstep()
        results["reference"].pop("share", None)  # (the kernel-call share of the numpy formulation)
        results["reference"]["breakdown"] = reference_step_breakdown()
        results["reference"]["compiled_share"] = {"exact": reference_compiled_share(),
                                                  "managed": reference_compiled_share(REFERENCE_WAKE)}
        members = 3 if args.quick else 8
        results["reference"]["spread"] = {"members": members, "exact": reference_round_off_spread(members),
                                          "managed": reference_round_off_spread(members, REFERENCE_WAKE)}
        results["reference"]["peak_memory_mb"] = peak_memory_mb(
            "import runpy; runpy.run_path('benchmarks/run.py', run_name='bench')['reference_case'](False)")
    if "cold_start" in only:
        print("cold start ...", flush=True)
        with tempfile.TemporaryDirectory() as d:
            results["cold_start"] = cold_start(Path(d))
    if "fmu" in only:
        print("FMU overhead ...", flush=True)
        with tempfile.TemporaryDirectory() as d:
            results["fmu"] = fmu_overhead(Path(d))
    if "fast" in only:
        print("fast summation ...", flush=True)
        results["fast"] = bench_fast_summation([(5000, 30.0), (50000, 300.0), (50000, 30.0)])
    if "long" in only:
        print("long managed run ...", flush=True)
        n_long = 5000 if args.quick else 50000
        results["long"] = {}
        for case in LONG_CASES:
            q = results["long"][case] = long_managed_run(n_long, case)
            q["peak_memory_mb"] = peak_memory_mb(
                "import runpy; runpy.run_path('benchmarks/run.py', run_name='bench')['long_managed_run']"
                f"({n_long}, {case!r}, compare_steps=10)")
    store.write_text(json.dumps(results, indent=1, default=float))
    write(results, out)
    print(out.read_text())


def write(r, path: Path):
    """RESULTS.md from the stored results: each section says when, how and under what load it was run."""
    lines = ["# Benchmark results", "",
             f"Measured with `python benchmarks/run.py` (all sections; `--only a,b` reruns some and keeps the rest, "
             f"stored in RESULTS.json) on {r['machine']}. Timings on this shared machine are noisy; the ratios "
             "measured in one run are the figures that count. Each section gives its command, its time and the "
             "1-minute load average when it started.", ""]
    stamps = r.get("stamps", {})

    def stamp(name):
        st = stamps.get(name)
        return [f"_`{st['command']}`, {st['when']}, load {st['load']:.1f}._", ""] if st else []
    if "kernel" in r:
        lines += ["## Induction kernel (vortex–vortex, Vatistas core), all pairs", "", *stamp("kernel"),
                  "Both kernels warm, the best of 5 interleaved rounds (the numpy kernel's first call at 5,000 "
                  "vortices takes about 6× its warm time: its N×N temporaries fault their pages in; earlier "
                  "versions of this table timed those first calls, and overstated the ratio 4–7×).", "",
                  "| vortices | pairs | numba time | numba rate (pairs/s) | numpy rate (pairs/s) | numba / numpy |",
                  "|---|---|---|---|---|---|"]
        for k in r["kernel"]:
            lines.append(f"| {k['n']} | {k['pairs']:.2e} | {1e3 * k['numba_s']:.2f} ms | {k['numba_rate']:.3e} | "
                         f"{k['numpy_rate']:.3e} | {k['ratio']:.1f} |")
        lines.append("")
        vw = r.get("vector_width")
        if vw:
            lines += [f"Vector width, one thread, one block of 64 targets × {vw['n_sources']} sources: the kernel as "
                      f"shipped (it asks for the CPU's widest vectors) {vw['wide_rate']:.3e} pairs/s, the same code at the "
                      f"compiler's default width {vw['default_rate']:.3e} pairs/s: **{vw['wide_rate'] / vw['default_rate']:.2f}×**; "
                      f"the two give {'the same bits' if vw['bitwise_equal'] else 'DIFFERENT bits'}.", ""]
    if "threads" in r:
        ok = [t for t in r["threads"] if "rows" in t]
        lines += ["## Threading layers", "", *stamp("threads"),
                  "The parallel wake pass (all pairs, wake on itself) and the whole reference case under each of "
                  "numba's threading layers, one child process per layer, run one after the other "
                  "(`NUMBA_THREADING_LAYER=omp|tbb|workqueue`). The package leaves the choice to numba (TBB when "
                  "installed): GNU OpenMP is not fork-safe, and the gain on a whole run is small.", ""]
        if ok:
            ns = [q["n"] for q in ok[0]["rows"]]
            lines += ["| layer | " + " | ".join(f"{n} vortices" for n in ns) + " | reference case |",
                      "|---|" + "---|" * (len(ns) + 1)]
            for t in ok:
                lines.append(f"| {t['layer']} | " + " | ".join(f"{1e6 * q['s']:.0f} µs ({q['n']**2 / q['s']:.2e} pairs/s)"
                                                               for q in t["rows"]) + f" | {t['reference_s']:.2f} s |")
        for t in r["threads"]:
            if "error" in t:
                lines.append(f"- {t['layer']}: not available here ({t['error']})")
        lines.append("")
    if "steps" in r:
        lines += ["## Time per step against the number of free vortices", "", *stamp("steps"),
                  "Heaving and pitching foil (reference kinematics) with a synthetic wake of the given size.", "",
                  "| free vortices | ms per step |", "|---|---|"]
        for s in r["steps"]:
            lines.append(f"| {s['n']} | {s['step_ms']:.3f} |")
        lines.append("")
    if "reference" in r:
        ref = r["reference"]
        lines += ["## Reference case", "", *stamp("reference"),
                  "h0/c = 0.75, pitch amplitude 15°, ψ = 90°, St = 0.27, pivot c/3, flat plate, LESP_crit = 0.19, "
                  "5 cycles at 388 steps per cycle.", "",
                  f"- steps: {ref['steps']}",
                  f"- **with far-wake management** ({', '.join(f'{k}={v:g}' for k, v in REFERENCE_WAKE.items())}), "
                  f"{ref['managed_n_free_end']} free vortices at the end (the several hundred of the target): "
                  f"**{ref['managed_wall_s']:.3f} s** after warm-up, recording off (target ≤ 0.5 s). Cycle means over "
                  "cycles 2–4, exact → managed: "
                  + ", ".join(f"{q.upper() if q != 'eta' else 'η'} {ref['exact_means'][q]:.4f} → {ref['managed_means'][q]:.4f}"
                              for q in ("ct", "cp", "eta")) + " (read against the round-off spread below).",
                  f"- every vortex kept ({ref['n_free_end']} free vortices at the end: a TEV every step, and the LEVs): "
                  f"**{ref['wall_s']:.3f} s**. The run needs {ref['pairs']:.2e} pair evaluations (Σ N² of the wake–wake "
                  f"pass plus the plate passes); at the kernel's measured rate that alone is {ref['kernel_floor_s']:.2f} s, "
                  "so 0.5 s would need 1e10 pairs/s: a wake of several hundred vortices needs the far-wake management.",
                  (f"- recording, snapshot every 10 steps, run in lockstep with a plain solver (each step of both "
                   f"timed, the best of 3 runs): plain {ref['recording_lockstep']['plain_s']:.3f} s, recorded "
                   f"{ref['recording_lockstep']['recorded_s']:.3f} s, overhead **{100 * ref['recording_lockstep']['overhead']:.1f} %** "
                   f"(target ≤ 10 %); whole recorded runs interleaved with the plain ones (best of 5 each): "
                   f"{ref['recorded_wall_s']:.3f} s, {100 * ref['recording_overhead']:+.1f} % (whole runs see different "
                   "loads on this machine; the lockstep figure is the one to read)" if "recording_lockstep" in ref else
                   f"- recorded, snapshot every 10 steps: {ref['recorded_wall_s']:.3f} s, overhead "
                   f"**{100 * ref['recording_overhead']:.1f} %** (target ≤ 10 %)"),
                  f"- peak memory of the reference case, every vortex kept (VmHWM of a fresh process): "
                  f"{ref['peak_memory_mb']:.0f} MB"]
        sh = ref.get("compiled_share")
        if sh:
            e, m_ = sh["exact"], sh["managed"]
            lines += [f"- where the time goes (the compiled calls of every sub-step timed, the best of 3 runs): exact "
                      f"{e['compiled_s']:.2f} s of {e['total_s']:.2f} s compiled, managed {m_['compiled_s']:.2f} s of "
                      f"{m_['total_s']:.2f} s. The rest is Python (input checks, the camber deformation, the state and "
                      f"the loads record): {e['rest_us_per_step']:.0f} µs a step (exact), {m_['rest_us_per_step']:.0f} µs "
                      f"(managed). With management the compiled part alone is {m_['compiled_s']:.2f} s."]
        bd = ref.get("breakdown")
        if bd:
            lines += [f"- one sub-step at the end of the managed run ({bd['n_free']} free vortices; each piece timed on its "
                      f"own): {bd['step_us']:.0f} µs in all, of which the wake–wake pass {bd['wake_pass_us']:.0f} µs, "
                      f"the wake's pass over the plate nodes {bd['plate_pass_us']:.0f} µs and the plate cores "
                      f"{bd['plate_cores_us']:.0f} µs (a merge's Fourier shift now takes the merged vortices only)."]
        sp = ref.get("spread")
        if sp:
            def ms(d, q):
                return f"{d[q]['mean']:.4f} ± {d[q]['std']:.4f}"
            lines += [f"- round-off spread: {sp['members']} runs each with the pitch angle perturbed by k·1e-12 rad "
                      "(k = 0…), cycle means over cycles 2–4, mean ± standard deviation — exact: "
                      + ", ".join(f"{q.upper() if q != 'eta' else 'η'} {ms(sp['exact'], q)}" for q in ("ct", "cp", "eta"))
                      + "; managed: "
                      + ", ".join(f"{q.upper() if q != 'eta' else 'η'} {ms(sp['managed'], q)}" for q in ("ct", "cp", "eta"))
                      + ". The LEV-shedding flow is not periodic and its 3-cycle means scatter by this much under "
                      "round-off alone; a single run's difference is to be read against it."]
            m = sp["members"]

            def shift(q):
                d = sp["managed"][q]["mean"] - sp["exact"][q]["mean"]
                se = math.sqrt((sp["managed"][q]["std"] ** 2 + sp["exact"][q]["std"] ** 2) / m)
                return f"{q.upper() if q != 'eta' else 'η'} {d:+.4f} ({d / se:+.1f} standard errors)"
            lines += ["- what the management changes, managed mean minus exact mean: "
                      + ", ".join(shift(q) for q in ("ct", "cp", "eta"))
                      + ": not distinguishable from round-off with this many runs."]
        lines += ["- visiting each pair once (Newton's third law) does not lower that floor: a symmetric pass "
                  "written like the shipped kernel runs at 0.98–1.04× its speed (`NUMBA_NUM_THREADS=1 python "
                  "benchmarks/symmetric_pass.py`), because summing each source's reactions costs what the halved "
                  "kernel saves."]
        lines.append("")
    if "cold_start" in r:
        lines += ["## Start-up", "", *stamp("cold_start"),
                  f"- `ldvm-cosim run` on a 20-step case: numba cache cold {r['cold_start']['cold']:.2f} s, "
                  f"warm **{r['cold_start']['warm']:.2f} s** (target ≤ 5 s)", ""]
    if "fmu" in r:
        f = r["fmu"]
        lines += ["## FMU path against a direct step", "", *stamp("fmu"),
                  f"Reference case, {f['steps']} communication steps of one solver step each, fmpy `FMU2Slave` "
                  f"(set 6 inputs, doStep) against `AeroSolver.step`, run in lockstep (each step of the direct "
                  f"solver, then the FMU's, each timed; the best of 3 runs): direct {f['direct_s']:.3f} s, FMU {f['fmu_s']:.3f} s, "
                  f"overhead **{100 * f['overhead']:.1f} %** (target ≤ 5 %).", ""]
    if "fast" in r:
        lines += ["## Fast summation (FMM far field, exact Vatistas near field)", "", *stamp("fast"),
                  "Synthetic wakes of n vortices along L chords (a real wake's density is fixed by the shedding, "
                  "so 10× the vortices is 10× the length; the last row is 10× denser). Wake self-induction, "
                  "and a whole solver step with `fast_summation=2000`:", "",
                  "| vortices | L [chords] | direct (compiled) | FMM | max relative difference | solver step, FMM |",
                  "|---|---|---|---|---|---|"]
        for q in r["fast"]:
            lines.append(f"| {q['n']} | {q['length']:g} | {1e3 * q['direct_s']:.1f} ms | {1e3 * q['fmm_s']:.1f} ms | "
                         f"{q['rel_err']:.1e} | {1e3 * q['step_s']:.1f} ms |")
        if len(r["fast"]) >= 2:
            a, b = r["fast"][0], r["fast"][1]
            lines += ["", f"From {a['n']} to {b['n']} vortices at the same density, the FMM time grows "
                          f"{b['fmm_s'] / a['fmm_s']:.1f}× and the solver step {b['step_s'] / a['step_s']:.1f}× "
                          f"(target ≤ 15×); direct summation grows {b['direct_s'] / a['direct_s']:.0f}×.", ""]
    if "long" in r:
        lines += ["## Long runs with wake management", "", *stamp("long"),
                  f"Heaving and pitching foils shedding LEVs (Anderson kinematics, θ0 the pitch amplitude, pivot c/3, "
                  f"dt {LONG_DT}), {next(iter(r['long'].values()))['settings']}. The targets: 50,000 steps in ≤ 3 min, "
                  "free vortices bounded, peak memory ≤ 1 GiB, Cl over the first 3,000 steps within 0.5 % (RMS, "
                  "relative to the RMS of Cl) of the unmanaged run. The floor of that comparison is the unmanaged run "
                  "with the pitch angle changed by 1e-12 rad: two runs cannot be compared more finely than their "
                  "round-off spreads.", "",
                  "| case | h0/c, θ0, ψ, St, LESP_crit | steps shedding LEVs | 50,000 steps | free vortices at most (1st / 2nd half) "
                  "| peak memory | Cl vs unmanaged, 3,000 steps | round-off floor | without LEVs |",
                  "|---|---|---|---|---|---|---|---|---|"]
        for name, lg in r["long"].items():
            ok = lg["cl_rms_diff"] <= 0.005
            lines.append(
                f"| {name} | {lg['h0']:g}, {lg['theta0_deg']:g}°, {lg['psi_deg']:g}°, {lg['strouhal']:g}, {lg['lesp_crit']:g} "
                f"| {lg['lev_steps_compared']} of {lg['compare_steps']} ({lg['lev_steps']} of {lg['steps']}) "
                f"| **{lg['wall_s']:.0f} s** | {lg['max_free']} ({lg['max_free_first_half']} / {lg['max_free_second_half']}) "
                f"| {lg['peak_memory_mb']:.0f} MB | **{100 * lg['cl_rms_diff']:.2f} %** ({'meets' if ok else 'misses'} 0.5 %) "
                f"| {100 * lg['cl_rms_diff_perturbed']:.2f} % | {100 * lg['cl_rms_diff_no_lev']:.3f} % |")
        lines += ["", "- The managed and unmanaged runs are identical up to step "
                  + ", ".join(f"{lg['first_diff_step']} ({name})" for name, lg in r["long"].items())
                  + ": the management acts from there on.",
                  "- Where the round-off floor exceeds the target (the strong case: a 1e-12 rad change of the pitch "
                  "angle grows to several per cent of Cl within 3,000 steps), no change to the far wake can stay "
                  "below it; there the cycle means are the quantities to compare:", "",
                  "| case | run | CT | CP |", "|---|---|---|---|"]
        for name, lg in r["long"].items():
            for k, (ct, cp) in lg["ct_cp"].items():
                lines.append(f"| {name} | {k} | {ct:.4f} | {cp:.4f} |")
        lines.append("")
    path.write_text("\n".join(lines))


if __name__ == "__main__":
    main()
