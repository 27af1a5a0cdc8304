"""Figures of a flutter study (matplotlib, Agg backend; each function writes one PNG and returns its path).

The growth rates of the time-domain search against linear theory, the responses below and above
the flutter speed, and a run to its limit cycle.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from ..studies.plotting import pyplot

__all__ = ["plot_growth_rates", "plot_responses", "plot_limit_cycle"]


def plot_growth_rates(td, path: Path) -> Path:
    """The growth rates of the time-domain search against linear theory.

    σ/ω_α of every time-domain run against U*, next to the Jones state space's least stable
    eigenvalue (linear theory), with the exact and the time-domain flutter speeds. A log decrement far
    outside the axes (beating of two close modes) is drawn at the edge.

    Parameters
    ----------
    td : TimeDomainFlutter
        The result of the time-domain search.
    path : Path
        The PNG to write.

    Returns
    -------
    Path
        ``path``.
    """
    from .linear import jones_state_matrix

    plt = pyplot(style=None)
    ev = sorted(td.evaluations, key=lambda e: e.speed_index)
    u = np.array([e.speed_index for e in ev])
    sig = np.array([e.growth.sigma for e in ev])
    ld = np.array([e.growth.log_decrement_sigma for e in ev])
    lin = td.linear
    lo, hi = min(u.min(), lin.flutter_speed) * 0.97, max(u.max(), lin.flutter_speed) * 1.03
    grid = np.linspace(lo, hi, 120)
    def least_stable(s):
        """The largest real part of the Jones model's oscillatory eigenvalues at U* = ``s`` (NaN if none)."""
        lam = np.linalg.eigvals(jones_state_matrix(td.params, s))
        lam = lam[np.abs(lam.imag) > 1e-6]
        return float(np.max(lam.real)) if lam.size else np.nan

    jones = np.array([least_stable(s) for s in grid])
    fig, ax = plt.subplots(figsize=(7, 4.2))
    ax.axhline(0.0, color="0.6", lw=0.8)
    if np.any(np.isfinite(jones)):
        ax.plot(grid, jones, "-", color="C0", lw=1.2, label="linear, Jones state space (least stable mode)")
    ax.plot(u, sig, "o", color="C3", label="LDVM + section, matrix-pencil fit")
    # the axes cover the fitted growth rates and the linear curve; a log decrement far outside them
    # (beating of two close modes, where one peak fit means nothing) is drawn at the edge
    ref = np.concatenate([sig, jones[np.isfinite(jones)]])
    span = max(float(np.ptp(ref)), 1e-4)
    lo_y, hi_y = float(ref.min()) - 0.1 * span, float(ref.max()) + 0.1 * span
    outside = (ld < lo_y) | (ld > hi_y)
    if np.any(~outside):
        ax.plot(u[~outside], ld[~outside], "x", color="k", ms=6, label="LDVM + section, log decrement of pitch")
    if np.any(outside):
        ax.plot(u[outside], np.clip(ld[outside], lo_y, hi_y), "^" if np.all(ld[outside] > hi_y) else "v",
                color="0.4", ms=5, label=f"log decrement off the axes ({int(outside.sum())} runs: modes beat)")
    ax.set_ylim(lo_y, hi_y)
    ax.axvline(lin.flutter_speed, color="C0", ls="--", lw=1,
               label=f"exact Theodorsen $U^*_F$ = {lin.flutter_speed:.4f}")
    ax.axvline(td.flutter_speed, color="C3", ls=":", lw=1.2, label=f"time domain $U^*_F$ = {td.flutter_speed:.4f}")
    ax.set_xlabel(r"$U^* = U/(b\omega_\alpha)$")
    ax.set_ylabel(r"growth rate $\sigma/\omega_\alpha$")
    ax.set_title(f"Growth rate of a small perturbation ({td.master} coupling, dt = {td.dt:.4g} c/U)", fontsize=10)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=130)
    plt.close(fig)
    return path


def plot_responses(td, path: Path, runs=None) -> Path:
    """Pitch, heave (and flap) responses below and above the flutter speed.

    Dashed, the envelope e^{σt} of the fitted growth rate (from a quarter of the run).

    Parameters
    ----------
    td : TimeDomainFlutter
        The result of the time-domain search.
    path : Path
        The PNG to write.
    runs : sequence of SpeedEvaluation, optional
        Evaluations with histories; by default the lowest stable and the highest unstable runs of the
        search.

    Returns
    -------
    Path
        ``path``.
    """
    plt = pyplot(style=None)
    if runs is None:
        stable = [e for e in td.evaluations if e.growth.sigma < 0 and e.history is not None]
        unstable = [e for e in td.evaluations if e.growth.sigma >= 0 and e.history is not None]
        runs = ([min(stable, key=lambda e: e.speed_index)] if stable else []) + \
               ([max(unstable, key=lambda e: e.speed_index)] if unstable else [])
    picks = sorted(runs, key=lambda e: e.speed_index)
    has_flap = any(np.any(e.history["beta"] != 0) for e in picks)
    rows = 3 if has_flap else 2
    fig, axes = plt.subplots(rows, len(picks), figsize=(5.2 * len(picks), 2.1 * rows + 0.6), sharex="col",
                             squeeze=False)
    for j, e in enumerate(picks):
        h = e.history
        t = h.with_initial("t")
        u_ratio = e.speed_index / td.flutter_speed
        kind = "stable" if e.growth.sigma < 0 else "unstable"
        axes[0, j].set_title(f"U* = {e.speed_index:.4f} ({u_ratio:.3f} U*_F, {kind}): "
                             f"σ/ω_α = {e.growth.sigma:+.4f}", fontsize=9)
        alpha = np.degrees(h.with_initial("alpha"))
        axes[0, j].plot(t, alpha, lw=0.9)
        rate = e.growth.sigma * h.meta.get("omega_alpha", 2.0 / e.speed_index)
        last = t >= t[-1] - 2.0 * math.pi / max(e.growth.frequency * h.meta.get("omega_alpha", 1.0), 1e-9)
        amp = float(np.max(np.abs(alpha[last])))
        env = amp * np.exp(rate * (t - t[-1]))
        fit_from = t[0] + 0.25 * (t[-1] - t[0])
        m = t >= fit_from
        axes[0, j].plot(t[m], env[m], "k--", lw=0.7)
        axes[0, j].plot(t[m], -env[m], "k--", lw=0.7)
        axes[0, j].set_ylabel("α [deg]")
        axes[1, j].plot(t, h.with_initial("h") / 0.5, lw=0.9, color="C1")
        axes[1, j].set_ylabel("h/b (up)")
        if has_flap:
            axes[2, j].plot(t, np.degrees(h.with_initial("beta")), lw=0.9, color="C2")
            axes[2, j].set_ylabel("β [deg]")
        axes[-1, j].set_xlabel("t [c/U]")
        for ax in axes[:, j]:
            ax.grid(alpha=0.3)
    fig.suptitle(f"Coupled LDVM + typical section ({td.master} coupling), α(0) = "
                 f"{math.degrees(picks[0].history.initial.alpha):.2g}°, LESP off; dashed: e^(σt) of the fit "
                 f"(from {0.25:.0%} of the run)", fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=130)
    plt.close(fig)
    return path


def plot_limit_cycle(hist, lc, path: Path, flutter_speed: float | None = None, lesp_crit: float | None = None) -> Path:
    """The run to the limit cycle.

    Pitch and heave histories, the pitch amplitude per cycle, the phase portrait and the LESP over the
    last cycles.

    Parameters
    ----------
    hist : CouplingHistory
        The coupled run's history.
    lc : LimitCycle
        Its limit-cycle analysis.
    path : Path
        The PNG to write.
    flutter_speed : float, optional
        U*_F, to state the speed as a ratio of it.
    lesp_crit : float, optional
        The critical LESP drawn as ±lines; default ``hist.meta["lesp_crit"]`` when there.

    Returns
    -------
    Path
        ``path``.
    """
    plt = pyplot(style=None)
    t = hist["t"]
    a = np.degrees(hist["alpha"])
    fig, axes = plt.subplots(2, 2, figsize=(11, 6.5))
    ax = axes[0, 0]
    ax.plot(hist.with_initial("t"), np.degrees(hist.with_initial("alpha")), lw=0.4)
    ax.set_xlabel("t [c/U]")
    ax.set_ylabel("α [deg]")
    ratio = f" ({lc.speed_index / flutter_speed:.3f} × U*_F = {flutter_speed:.4g})" if flutter_speed else ""
    ax.set_title(f"U* = {lc.speed_index:.4g}{ratio}: pitch; heave amplitude {lc.h_amplitude:.4f} c", fontsize=9)
    ax = axes[0, 1]
    d = hist["alpha"] - lc.alpha_mean
    up = np.nonzero((d[:-1] < 0) & (d[1:] >= 0))[0]
    amps, times = [], []
    for i0, i1 in zip(up[:-1], up[1:], strict=True):
        seg = a[i0:i1 + 1]
        amps.append(0.5 * (seg.max() - seg.min()))
        times.append(t[i1])
    ax.plot(times, amps, ".-", ms=3)
    ax.axhline(math.degrees(lc.alpha_amplitude), color="C3", ls="--", lw=0.8,
               label=f"limit cycle: {math.degrees(lc.alpha_amplitude):.2f}°")
    ax.set_xlabel("t [c/U]")
    ax.set_ylabel("pitch amplitude per cycle [deg]")
    ax.set_title(f"settling ({'settled' if lc.settled else 'not settled'}: "
                 f"{100 * lc.amplitude_change:+.2f} % over the last {lc.cycles} cycles)", fontsize=9)
    ax.legend(fontsize=8)
    last = t >= t[-1] - lc.cycles * lc.period
    ax = axes[1, 0]
    ax.plot(a[last], np.degrees(hist["alpha_dot"][last]), lw=0.7)
    ax.set_xlabel("α [deg]")
    ax.set_ylabel("dα/dt [deg per c/U]")
    ax.set_title(f"phase portrait, last {lc.cycles} cycles: ω/ω_α = {lc.frequency_ratio:.4f}, "
                 f"k = {lc.reduced_frequency:.4f}", fontsize=9)
    ax = axes[1, 1]
    ax.plot(t[last], hist["lesp"][last], lw=0.7, label="LESP = A0")
    if lesp_crit is None:
        lesp_crit = hist.meta.get("lesp_crit")
    if lesp_crit:
        for sgn in (1, -1):
            ax.axhline(sgn * lesp_crit, color="C3", ls="--", lw=0.8)
    shed = hist["lev_shed"][last] > 0
    ax.plot(t[last][shed], hist["lesp"][last][shed], ".", ms=2, color="C3", label="LEV shed")
    ax.set_xlabel("t [c/U]")
    ax.set_ylabel("LESP")
    ax.legend(fontsize=8, loc="upper right")
    ax.set_title("leading-edge suction parameter, last cycles", fontsize=9)
    for axx in axes.flat:
        axx.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=130)
    plt.close(fig)
    return path
