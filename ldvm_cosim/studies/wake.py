"""Wake pictures: run a case with the MCAP recorder and draw one of its wake snapshots.

The picture is in the frame of the undisturbed fluid (the foil moves in −x, so the wake trails to
+x), with the camber line and flap drawn at the snapshot's instant. Vortices are coloured by the sign
of their circulation (clockwise positive, red; anticlockwise, blue), sized by |Γ|; leading-edge
vortices are triangles, trailing-edge vortices dots.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from .plotting import pyplot, save

__all__ = ["record_case", "draw_snapshot", "wake_figure"]


def record_case(config, motion, n_steps: int, path: str | Path, snapshot_every: int = 50) -> Path:
    """Simulate ``motion`` for ``n_steps`` with a recorder writing wake snapshots to ``path``.

    Parameters
    ----------
    config : SolverConfig
        The solver's configuration.
    motion : callable or Motion
        The prescribed motion (as for :func:`ldvm_cosim.simulate.simulate`).
    n_steps : int
        Number of steps.
    path : str or Path
        The MCAP file to write (its folder is made).
    snapshot_every : int, optional
        Steps between wake snapshots.

    Returns
    -------
    Path
        ``path``.
    """
    from ..recording import Recorder
    from ..simulate import simulate
    from ..aero.solver import AeroSolver

    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    solver = AeroSolver(config)
    with Recorder(solver, path, snapshot_every=snapshot_every) as rec:
        simulate(None, motion, n_steps=n_steps, solver=solver, stepper=rec)
    return path


def draw_snapshot(ax, snap, x_window: float = 12.0, gamma_scale: float | None = None, title: str = "",
                  z_limit: float | None = None) -> None:
    """Draw a wake snapshot on ``ax``: the foil and the vortices behind the leading edge.

    The x axis is measured from the snapshot's leading edge (fluid frame). Vortices with Γ > 0
    (clockwise) are red, others blue, sized by |Γ|/``gamma_scale``; LEVs are triangles, TEVs dots.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
        The axes to draw on.
    snap : ldvm_cosim.recording.WakeSnapshot
        The snapshot.
    x_window : float, optional
        Chords behind the leading edge to show (from 1 chord ahead of it).
    gamma_scale : float, optional
        The |Γ| of the largest marker [length²/time]; the snapshot's max |Γ| by default.
    title : str, optional
        The axes' title.
    z_limit : float, optional
        The z range ±z_limit [c]; automatic by default.
    """
    x0 = float(snap.camber_x[0])
    sel = (snap.x > x0 - 1.0) & (snap.x < x0 + x_window)
    x, z, g, kind = snap.x[sel], snap.z[sel], snap.gamma[sel], snap.kind[sel]
    scale = gamma_scale or (float(np.max(np.abs(g))) if g.size else 1.0)
    size = 4.0 + 40.0 * np.clip(np.abs(g) / scale, 0, 1)
    colour = np.where(g > 0, "tab:red", "tab:blue")
    for is_lev, marker in ((False, "o"), (True, "^")):
        m = (kind == 1) == is_lev
        if m.any():
            ax.scatter(x[m] - x0, z[m], s=size[m], c=colour[m], marker=marker, linewidths=0, alpha=0.8,
                       label=("LEV" if is_lev else "TEV"))
    ax.plot(snap.camber_x - x0, snap.camber_z, color="k", lw=2.2)
    if snap.hinge is not None and len(snap.flap_x):
        ax.plot(snap.flap_x - x0, snap.flap_z, color="tab:green", lw=2.2)
    ax.set_aspect("equal")
    ax.set_xlim(-1.0, x_window)
    if z_limit is not None:
        ax.set_ylim(-z_limit, z_limit)
    ax.set_xlabel("x / c from the leading edge (fluid frame)")
    ax.set_ylabel("z / c")
    if title:
        ax.set_title(title)


def wake_figure(recordings: list[tuple[str, Path]], path: str | Path, x_window: float = 12.0) -> Path:
    """One panel per ``(title, recording)``, each showing its last snapshot; one colour scale.

    Every panel has the same z range (so that they line up) and equal axes.

    Parameters
    ----------
    recordings : list of (str, Path)
        The panels' titles and MCAP recordings.
    path : str or Path
        The figure file to write.
    x_window : float, optional
        Chords behind the leading edge to show.

    Returns
    -------
    Path
        The written figure.
    """
    from ..recording import read_recording

    plt = pyplot()
    snaps = [(title, read_recording(p).snapshots[-1]) for title, p in recordings]
    gmax = max((float(np.max(np.abs(s.gamma))) for _, s in snaps if len(s)), default=1.0)
    zlim = 0.5
    for _, s in snaps:  # one z range for every panel, so that they line up
        x0 = float(s.camber_x[0])
        sel = (s.x > x0 - 1.0) & (s.x < x0 + x_window)
        zlim = max(zlim, float(np.max(np.abs(s.z[sel]), initial=0.0)), float(np.max(np.abs(s.camber_z))))
    zlim *= 1.1
    panel_h = 7.8 * 2.0 * zlim / (x_window + 1.0) + 0.8  # equal axes: the panel's own height, plus titles
    fig, axes = plt.subplots(len(snaps), 1, figsize=(9, panel_h * len(snaps)), squeeze=False)
    for ax, (title, snap) in zip(axes[:, 0], snaps):
        draw_snapshot(ax, snap, x_window, gmax, f"{title}  (t = {snap.t:.2f} c/U)", z_limit=zlim)
    axes[0, 0].legend(loc="upper right", markerscale=1.2)
    fig.tight_layout()
    return save(fig, path)
