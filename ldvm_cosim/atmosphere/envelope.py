"""The peak-load envelope of a typical section against the 1 − cos gust's gradient length H.

For each H the coupled LDVM response (:func:`~ldvm_cosim.atmosphere.response.gust_response`) and
the linear reference (:mod:`ldvm_cosim.theory.gust_section`, exact Theodorsen and Sears by default)
are run from rest over the same window, the gust's length 2H plus ``settle`` c/U, and their peaks
|h/b|, |α| and |C_l| compared: the sizing curve of gust loads against H, and a check of the LDVM at
small amplitude, where the two must agree.
"""

from __future__ import annotations

import math

import numpy as np

from .profiles import OneMinusCosine

__all__ = ["REFERENCES", "QUANTITIES", "gust_envelope", "linear_envelope", "envelope_table", "plot_envelope",
           "parse_lengths"]

#: The linear references: "frequency" (exact C(k) and Sears, FFT) or "state-space" (Wagner–Küssner).
REFERENCES = ("frequency", "state-space")

#: The peaks compared: (key in the summaries, label).
QUANTITIES = (("h_over_b", "|h/b|"), ("alpha_deg", "|alpha| [deg]"), ("cl", "|Cl|"))


def parse_lengths(text) -> list[float]:
    """Gradient lengths H [chords] from "2.5,5,10" (or a list of numbers).

    Parameters
    ----------
    text : str or sequence of float
        Comma-separated numbers, or the numbers.

    Returns
    -------
    list of float
        The lengths, in the order given.

    Raises
    ------
    ValueError
        For an empty list, an entry that is not a number, or a length that is not finite and > 0,
        naming the entry.
    """
    items = [s.strip() for s in text.split(",")] if isinstance(text, str) else list(text)
    if not items or items == [""]:
        raise ValueError("gradient lengths: none given (expected e.g. 2.5,5,10,25 chords)")
    out = []
    for item in items:
        try:
            if isinstance(item, bool):
                raise TypeError
            value = float(item)
        except (TypeError, ValueError):
            raise ValueError(f"gradient length {item!r}: not a number (chords)") from None
        if not (math.isfinite(value) and value > 0):
            raise ValueError(f"gradient length {item!r}: must be finite and > 0 (chords)")
        out.append(value)
    return out


def _linear_peaks(params, speed_index, gust, duration, reference, dt=0.005):
    """The linear reference's |peaks| over [0, duration] (``reference`` in :data:`REFERENCES`)."""
    from ..theory.gust_section import frequency_response, state_space_response

    run = frequency_response if reference == "frequency" else state_space_response
    peaks = run(params, speed_index, gust, duration, dt=dt).peaks()
    return {key: abs(peaks[f"{key}_peak"]["value"]) for key, _ in QUANTITIES}


def linear_envelope(params, speed_index: float, lengths, *, amplitude: float = 0.01, settle: float = 30.0,
                    reference: str = "frequency", dt: float = 0.01) -> dict:
    """The linear reference's peaks alone, for many H (a sizing curve; no LDVM run).

    Parameters
    ----------
    params : SectionParameters
        The 2-DOF section.
    speed_index : float
        U* = U/(b ω_α).
    lengths : sequence of float
        Gradient lengths H [chords].
    amplitude, settle, reference
        As for :func:`gust_envelope`.
    dt : float, optional
        The reference's sampling [c/U].

    Returns
    -------
    dict
        ``length`` (list of H) and, per quantity key (``h_over_b``, ``alpha_deg``, ``cl``), the list
        of peaks; ``reference``.
    """
    lengths = parse_lengths(lengths)
    if reference not in REFERENCES:
        raise ValueError(f"gust envelope: reference = {reference!r}: expected one of {list(REFERENCES)}")
    out = {"length": lengths, "reference": reference, **{key: [] for key, _ in QUANTITIES}}
    for length in lengths:
        gust = OneMinusCosine(float(amplitude), length)
        peaks = _linear_peaks(params, speed_index, gust, gust.duration + float(settle), reference, dt)
        for key, _ in QUANTITIES:
            out[key].append(peaks[key])
    return out


def gust_envelope(params, speed_index: float, lengths, *, amplitude: float = 0.01, settle: float = 30.0,
                  dt: float = 0.015, master: str = "explicit", fmus=None, reference: str = "frequency",
                  progress: bool = False, log=None) -> dict:
    """Peak |h/b|, |α| and |C_l| of the LDVM and of the linear reference for each H in ``lengths``.

    Parameters
    ----------
    params : SectionParameters
        The 2-DOF typical section (the linear reference has no flap).
    speed_index : float
        U* = U/(b ω_α), below flutter and divergence.
    lengths : sequence of float
        Gradient lengths H [chords], each finite and > 0.
    amplitude : float, optional
        The gust's peak w/U (small: the comparison is linear), nonzero and finite.
    settle : float, optional
        The window after the gust has passed the leading edge [c/U], ≥ 0.
    dt : float, optional
        The aerofoil step [c/U].
    master : {"explicit", "implicit"}, optional
        The coupling master.
    fmus : tuple of paths, optional
        Run the aerofoil and section FMUs (as for :func:`~.response.gust_response`).
    reference : {"frequency", "state-space"}, optional
        The linear reference (:data:`REFERENCES`).
    progress : bool, optional
        Progress bars.
    log : callable, optional
        Called with a line of text per H.

    Returns
    -------
    dict
        ``speed_index``, ``amplitude``, ``dt``, ``master``, ``path``, ``reference`` and ``rows``: per H,
        ``length``, ``duration`` and, for each quantity (``h_over_b``, ``alpha_deg``, ``cl``), the
        LDVM peak ``ldvm``, the reference's ``linear`` and ``error`` = ldvm/linear − 1.

    Raises
    ------
    ValueError
        For a bad length (:func:`parse_lengths`), amplitude, settle, reference or master, naming it.
    """
    from .response import gust_response

    lengths = parse_lengths(lengths)
    if isinstance(amplitude, bool) or not isinstance(amplitude, (int, float)) or not math.isfinite(amplitude) \
            or amplitude == 0:
        raise ValueError(f"gust envelope: amplitude = {amplitude!r}: expected a finite nonzero number (w/U)")
    if isinstance(settle, bool) or not isinstance(settle, (int, float)) or not (math.isfinite(settle) and settle >= 0):
        raise ValueError(f"gust envelope: settle = {settle!r}: expected a finite number >= 0 (c/U)")
    if reference not in REFERENCES:
        raise ValueError(f"gust envelope: reference = {reference!r}: expected one of {list(REFERENCES)}")
    say = log or (lambda msg: None)
    rows = []
    summary = {}
    for length in lengths:
        gust = OneMinusCosine(float(amplitude), length)
        duration = gust.duration + float(settle)
        summary, _ = gust_response(params, speed_index, gust, dt=dt, duration=duration, master=master, fmus=fmus,
                                   progress=progress)
        linear = _linear_peaks(params, speed_index, gust, summary["duration"], reference)
        row = {"length": length, "duration": summary["duration"]}
        for key, _ in QUANTITIES:
            ldvm = abs(summary[f"{key}_peak"]["value"])
            row[key] = {"ldvm": ldvm, "linear": linear[key], "error": ldvm / linear[key] - 1.0}
        rows.append(row)
        say(f"H = {length:g}: " + ", ".join(f"{label} {row[key]['ldvm']:.5g} (linear {row[key]['linear']:.5g}, "
                                            f"{100 * row[key]['error']:+.2f} %)" for key, label in QUANTITIES))
    return {"speed_index": float(speed_index), "amplitude": float(amplitude), "dt": float(dt), "settle": float(settle),
            "master": master, "path": "python" if fmus is None else "fmu", "reference": reference, "rows": rows}


def envelope_table(result: dict) -> str:
    """A fixed-width table of :func:`gust_envelope`'s result: per H, each peak (LDVM, linear, error %).

    Parameters
    ----------
    result : dict
        From :func:`gust_envelope`.

    Returns
    -------
    str
        The table, one line per H, with a header.
    """
    head = f"{'H [c]':>7}" + "".join(f"  {label + ' LDVM':>19} {'linear':>10} {'err %':>7}" for _, label in QUANTITIES)
    lines = [f"peak loads against the gradient length: U* = {result['speed_index']:g}, w/U = "
             f"{result['amplitude']:g}, {result['master']} master ({result['path']}), dt = {result['dt']:g}, "
             f"linear reference: {result['reference']}", head]
    for row in result["rows"]:
        lines.append(f"{row['length']:>7g}" + "".join(
            f"  {row[key]['ldvm']:>19.5g} {row[key]['linear']:>10.5g} {100 * row[key]['error']:>+7.2f}"
            for key, _ in QUANTITIES))
    return "\n".join(lines)


def plot_envelope(result: dict, path, title: str | None = None, curve: dict | None = None):
    """The envelope as a figure: each peak against H, LDVM markers over the linear reference.

    The peaks are divided by the gust's amplitude w/U (so that they read as gains).

    Parameters
    ----------
    result : dict
        From :func:`gust_envelope`.
    path : str or Path
        The image file (PNG, ...).
    title : str, optional
        The figure's title.
    curve : dict, optional
        :func:`linear_envelope` at more H, drawn as the reference's line; otherwise the line joins
        the reference's values at the LDVM's H.

    Returns
    -------
    Path
        ``path``.
    """
    from pathlib import Path

    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    lengths = np.array([row["length"] for row in result["rows"]])
    amp = abs(result["amplitude"])
    fig, axes = plt.subplots(1, 3, figsize=(12, 3.8), constrained_layout=True)
    from matplotlib.ticker import NullFormatter, ScalarFormatter

    for ax, (key, label) in zip(axes, QUANTITIES, strict=True):
        ldvm = np.array([row[key]["ldvm"] for row in result["rows"]]) / amp
        if curve is None:
            line_h, line = lengths, np.array([row[key]["linear"] for row in result["rows"]]) / amp
        else:
            line_h, line = np.array(curve["length"]), np.array(curve[key]) / amp
        ax.plot(line_h, line, "-", color="0.3", label=f"linear ({result['reference']})")
        ax.plot(lengths, ldvm, "o", color="C0", label=f"LDVM, {result['master']} ({result['path']})")
        ax.set_xscale("log")
        ax.set_xticks(lengths)
        ax.xaxis.set_major_formatter(ScalarFormatter())
        ax.xaxis.set_minor_formatter(NullFormatter())
        ax.set_xlabel("gradient length H [chords]")
        ax.set_ylabel(f"peak {label} / (w/U)")
        ax.grid(True, which="both", alpha=0.3)
    axes[0].legend(fontsize=8)
    fig.suptitle(title or f"1 - cos gust, peak response against H (U* = {result['speed_index']:g}, "
                          f"w/U = {result['amplitude']:g})")
    path = Path(path)
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path
