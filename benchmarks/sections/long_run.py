"""Long runs with far-wake management: heaving and pitching foils shedding LEVs, their cost, memory
and bounded wakes, and their loads against the unmanaged run (read against the round-off floor)."""

from __future__ import annotations

import math
import time
from dataclasses import replace

import numpy as np

from ldvm_cosim import SolverConfig
from ldvm_cosim.motion import anderson
from ldvm_cosim.simulate import simulate

from ..markdown import Bullets, Table
from ..measure import peak_memory_mb

NAME = "long"
LABEL = "long managed run"
TITLE = "Long runs with wake management"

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
                   reading="pitch_amplitude", strouhal_basis="heave")
    return kin, SolverConfig(pivot=1 / 3, lesp_crit=c["lesp_crit"], dt=LONG_DT)


def long_managed_run(n_steps: int, case: str = "moderate", compare_steps: int = 3000) -> dict:
    """A heaving and pitching foil shedding LEVs (``LONG_CASES[case]``), n_steps with wake management;
    and its Cl over the first ``compare_steps`` against the unmanaged run.

    The yardstick for the comparison: the unmanaged run again with the pitch angle perturbed by
    1e-12 rad at every step (the round-off floor: a comparison cannot resolve less), and the same
    comparison with LEV shedding off (what the management does to a flow without LEVs). With
    ``compare_steps`` shorter than two periods the comparison is left out.
    """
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
        return replace(b, alpha=b.alpha + 1e-12)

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


def measure(quick: bool, results: dict) -> dict:
    """Every case of :data:`LONG_CASES` (``long``), each with the peak memory of a short run in a fresh process."""
    n_long = 5000 if quick else 50000
    out = {}
    for case in LONG_CASES:
        q = out[case] = long_managed_run(n_long, case)
        q["peak_memory_mb"] = peak_memory_mb(
            "from benchmarks.sections.long_run import long_managed_run; "
            f"long_managed_run({n_long}, {case!r}, compare_steps=10)")
    return {"long": out}


def describe(results: dict) -> list | None:
    """The cases' table, where the runs part, and the cycle means; None when never measured."""
    if "long" not in results:
        return None
    runs = results["long"]
    rows = []
    for name, lg in runs.items():
        ok = lg["cl_rms_diff"] <= 0.005
        rows.append([name, f"{lg['h0']:g}, {lg['theta0_deg']:g}°, {lg['psi_deg']:g}°, {lg['strouhal']:g}, "
                           f"{lg['lesp_crit']:g}",
                     f"{lg['lev_steps_compared']} of {lg['compare_steps']} ({lg['lev_steps']} of {lg['steps']})",
                     f"**{lg['wall_s']:.0f} s**",
                     f"{lg['max_free']} ({lg['max_free_first_half']} / {lg['max_free_second_half']})",
                     f"{lg['peak_memory_mb']:.0f} MB",
                     f"**{100 * lg['cl_rms_diff']:.2f} %** ({'meets' if ok else 'misses'} 0.5 %)",
                     f"{100 * lg['cl_rms_diff_perturbed']:.2f} %", f"{100 * lg['cl_rms_diff_no_lev']:.3f} %"])
    return [f"Heaving and pitching foils shedding LEVs (Anderson kinematics, θ0 the pitch amplitude, pivot c/3, "
            f"dt {LONG_DT}), {next(iter(runs.values()))['settings']}. The targets: 50,000 steps in ≤ 3 min, "
            "free vortices bounded, peak memory ≤ 1 GiB, Cl over the first 3,000 steps within 0.5 % (RMS, "
            "relative to the RMS of Cl) of the unmanaged run. The floor of that comparison is the unmanaged run "
            "with the pitch angle changed by 1e-12 rad: two runs cannot be compared more finely than their "
            "round-off spreads.",
            Table(["case", "h0/c, θ0, ψ, St, LESP_crit", "steps shedding LEVs", "50,000 steps",
                   "free vortices at most (1st / 2nd half)", "peak memory", "Cl vs unmanaged, 3,000 steps",
                   "round-off floor", "without LEVs"], rows),
            Bullets(["The managed and unmanaged runs are identical up to step "
                     + ", ".join(f"{lg['first_diff_step']} ({name})" for name, lg in runs.items())
                     + ": the management acts from there on.",
                     "Where the round-off floor exceeds the target (the strong case: a 1e-12 rad change of the pitch "
                     "angle grows to several per cent of Cl within 3,000 steps), no change to the far wake can stay "
                     "below it; there the cycle means are the quantities to compare:"]),
            Table(["case", "run", "CT", "CP"],
                  [[name, k, f"{ct:.4f}", f"{cp:.4f}"] for name, lg in runs.items() for k, (ct, cp) in lg["ct_cp"].items()])]
