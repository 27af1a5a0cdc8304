"""Figure set-up for the package (matplotlib on the Agg backend: files only, no display).

:func:`pyplot` is the one place where matplotlib is selected and configured; the studies, the
flutter figures (:mod:`ldvm_cosim.flutter.plots`) and the validation report
(:mod:`ldvm_cosim.validation.report`) all take pyplot from it. The studies' look (:data:`STUDY_STYLE`)
is its default; the other two ask for matplotlib's own defaults, which their figures were drawn
with. Importing this module loads neither matplotlib nor the solver.
"""

from __future__ import annotations

from pathlib import Path

__all__ = ["pyplot", "save", "error_bars", "STUDY_STYLE", "READING_LABEL", "LEV_LABEL"]

READING_LABEL = {"max_aoa": "α0 = max. angle of attack", "pitch_amplitude": "α0 = pitch amplitude (2016)"}

STUDY_STYLE = {"figure.dpi": 110, "savefig.dpi": 110, "font.size": 9, "axes.titlesize": 9,
               "axes.labelsize": 9, "legend.fontsize": 7.5, "axes.grid": True, "grid.alpha": 0.3,
               "lines.linewidth": 1.3, "lines.markersize": 4}
"""The rc settings of the study figures: small fonts and a light grid, for pages of several panels."""


def LEV_LABEL(lesp_crit) -> str:  # noqa: N802 - reads as a label table
    """Legend label of a LEV setting: ``"LEV off"`` for None, else ``"LESP_crit <value>"``."""
    return "LEV off" if lesp_crit is None else f"LESP_crit {lesp_crit:g}"


def pyplot(style: dict | None = STUDY_STYLE):
    """matplotlib.pyplot on the Agg backend, with ``style`` applied.

    The backend is chosen without forcing it, so that a caller who has already picked one (a
    notebook, a test) keeps it.

    Parameters
    ----------
    style : dict or None
        rc settings to apply (``matplotlib.rcParams.update``); None leaves the rc settings as they
        are. The default is :data:`STUDY_STYLE`.

    Returns
    -------
    module
        ``matplotlib.pyplot``.
    """
    import matplotlib

    matplotlib.use("Agg", force=False)
    import matplotlib.pyplot as plt

    if style is not None:
        plt.rcParams.update(style)
    return plt


def error_bars(ax, x, table, column: str, color=None, alpha: float = 1.0):
    """Error bars of ± one standard error on a plotted series, where the table has them.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
        The axes the series is drawn in.
    x : array_like
        The series' abscissae (one per row of ``table``).
    table : ResultsTable
        The rows plotted; its ``<column>_stderr`` column (standard error over the cycles of a run,
        or of the replica mean: :mod:`ldvm_cosim.sweep.replicas`) gives the bars.
    column : str
        The plotted column (``ct``, ``cp``, ``eta``).
    color, alpha
        The series' colour and opacity.

    Returns
    -------
    matplotlib.container.ErrorbarContainer or None
        The bars; None when the table has no standard errors for ``column`` (tables made before
        they were recorded, or runs with fewer than 4 averaged cycles).
    """
    import numpy as np

    name = f"{column}_stderr"
    if name not in table or len(table) == 0:
        return None
    err = np.asarray(table[name], dtype=float)
    if not np.isfinite(err).any():
        return None
    return ax.errorbar(np.asarray(x, dtype=float), np.asarray(table[column], dtype=float), yerr=np.nan_to_num(err),
                       fmt="none", ecolor=color, elinewidth=0.8, capsize=2, alpha=alpha)


def save(fig, path: str | Path) -> Path:
    """Write ``fig`` as PNG and close it.

    Parameters
    ----------
    fig : matplotlib.figure.Figure
        The figure.
    path : str or Path
        The file to write (its folder is made).

    Returns
    -------
    Path
        ``path``.
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, bbox_inches="tight")
    import matplotlib.pyplot as plt

    plt.close(fig)
    return path
