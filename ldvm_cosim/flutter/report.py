"""The text report of a flutter study: what ``ldvm-cosim flutter`` prints without ``--json``."""

from __future__ import annotations

__all__ = ["format_report"]


def format_report(result: dict) -> str:
    """A short human-readable summary of :func:`~.workflow.run_study`'s result.

    Parameters
    ----------
    result : dict
        :func:`~.workflow.run_study`'s result.

    Returns
    -------
    str
        The report, lines joined by newlines.
    """
    lines = []
    s = result["section"]
    flap = "" if s.get("c") is None else (f", flap c = {s['c']:g}, x_beta = {s['x_beta']:g}, r_beta^2 = "
                                          f"{s['r_beta2']:g}, omega_beta = {s['omega_beta']:g}")
    lines.append(f"section: mu = {s['mu']:g}, a = {s['a']:g}, x_alpha = {s['x_alpha']:g}, r_alpha^2 = "
                 f"{s['r_alpha2']:g}, omega_h = {s['omega_h']:g}{flap}")
    lines.append(f"{'method':<28}{'U*_F = U/(b w_a)':>18}{'k = wb/U':>12}{'w/w_a':>10}")

    def row(name, d, extra=""):
        """Append one table row: a method's flutter speed, reduced frequency and frequency ratio."""
        if d["flutter_speed"] is None:
            lines.append(f"{name:<28}{'no flutter':>18}")
            return
        lines.append(f"{name:<28}{d['flutter_speed']:>18.5f}{d['reduced_frequency']:>12.5f}"
                     f"{d['frequency_ratio']:>10.5f}{extra}")

    if result["method"] == "time-domain":
        row("exact (Theodorsen)", result["linear"])
        row("Jones state space", result["jones"])
        row(f"time domain ({result['master']})", result,
            f"   {100 * result['relative_difference']:+.2f} % vs exact")
        lines.append(f"  aerofoil step dt = {result['dt']:.5g} c/U, runs of {result['duration']:.4g} c/U, "
                     f"{len(result['evaluations'])} runs{'' if result['converged'] else ' (bracket not converged)'}")
        for e in result["evaluations"]:
            lines.append(f"    U* = {e['speed_index']:.5f}: sigma/w_a = {e['sigma']:+.5f} "
                         f"(log decrement {e['log_decrement_sigma']:+.5f}), w/w_a = {e['frequency_ratio']:.4f}")
    else:
        row("exact (Theodorsen)" if result["method"] == "exact" else "Jones state space", result)
    u_div = result.get("divergence_speed")
    if u_div is not None:
        first = result.get("instability")
        note = " (before flutter: the section diverges first)" if first == "divergence" else ""
        lines.append(f"static divergence at U*_D = {u_div:.5f}{note}")
    for lc in result.get("limit_cycles", []):
        lines.append(f"limit cycle at U* = {lc['speed_index']:.5g} ({lc['flutter_speed_ratio']:.3f} U*_F): pitch "
                     f"amplitude {lc['alpha_amplitude_deg']:.3f} deg, heave amplitude {lc['h_amplitude']:.4f} c, "
                     f"w/w_a = {lc['frequency_ratio']:.4f}, k = {lc['reduced_frequency']:.4f}, "
                     f"{'settled' if lc['settled'] else 'NOT settled'} "
                     f"(amplitude change {100 * lc['amplitude_change']:+.2f} % over the last {lc['cycles']} cycles), "
                     f"{lc['levs_shed']} LEVs shed")
        if lc.get("recording"):
            lines.append(f"  recording: {lc['recording']}")
    for f in result.get("figures", []):
        lines.append(f"figure: {f}")
    return "\n".join(lines)
