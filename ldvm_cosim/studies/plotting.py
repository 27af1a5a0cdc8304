"""Shared figure style for the studies (matplotlib, Agg backend: files only, no display)."""

from __future__ import annotations

from pathlib import Path

__all__ = ["pyplot", "save", "READING_LABEL", "LEV_LABEL"]

READING_LABEL = {"max_aoa": "α0 = max. angle of attack", "pitch_amplitude": "α0 = pitch amplitude (2016)"}


def LEV_LABEL(lesp_crit) -> str:  # noqa: N802 - reads as a label table
    return "LEV off" if lesp_crit is None else f"LESP_crit {lesp_crit:g}"


def pyplot():
    """matplotlib.pyplot on the Agg backend, with the studies' rc settings."""
    import matplotlib

    matplotlib.use("Agg", force=False)
    import matplotlib.pyplot as plt

    plt.rcParams.update({"figure.dpi": 110, "savefig.dpi": 110, "font.size": 9, "axes.titlesize": 9,
                         "axes.labelsize": 9, "legend.fontsize": 7.5, "axes.grid": True, "grid.alpha": 0.3,
                         "lines.linewidth": 1.3, "lines.markersize": 4})
    return plt


def save(fig, path: str | Path) -> Path:
    """Write ``fig`` as PNG and close it."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, bbox_inches="tight")
    import matplotlib.pyplot as plt

    plt.close(fig)
    return path
