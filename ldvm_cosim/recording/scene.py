"""How a run looks in Rerun: entity paths, colours, the foil-following frame and the blueprint.

Shared by the file replay (:mod:`.replay`) and the live viewer (:mod:`.live`). Imports ``rerun``
lazily (inside functions), so that the recorder works without it.

Entities (all 2-D geometry under ``/world``, drawn with z up; coordinates in the foil-following
frame: x' = x − x_ref(t), z unchanged):

* ``/world/foil/camber`` the camber line ahead of the hinge (the whole foil if rigid),
  ``/world/foil/flap`` the flap (hinge to trailing edge), ``/world/foil/hinge`` the hinge point;
* ``/world/wake/tev`` and ``/world/wake/lev`` the free vortices: colour by sign (clockwise, Γ > 0:
  red for TEVs, orange for LEVs; counter-clockwise, Γ < 0: blue for TEVs, green for LEVs) and by
  strength (grey for |Γ| → 0, full colour at the run's 95th percentile of |Γ| of that kind); LEVs
  are drawn larger;
* ``/world/gust/profile`` and ``/world/gust/arrows`` the frozen gust field w_g(X) over the chord and
  the wake, drawn about the z = 0 line (arrows every tenth of a chord, up for w_g > 0, the largest
  gust of the run half a chord long), ``/world/gust/chord`` the gust that each chord point meets,
  as arrows from the camber line (only in snapshots that carry a gust field);
* ``/plots/loads/{cl,cd,cm,ch}``, ``/plots/lesp/{lesp,crit_pos,crit_neg}``,
  ``/plots/angles/{alpha,beta}`` [deg], ``/plots/heave/h`` [length], ``/plots/gust/w`` the gust
  reaching the leading edge [length/time] (recordings that have the per-step gust);
  ``/plots/modes/q_j`` the modal coordinates and ``/plots/modal_forces/q_force_j`` the generalised
  forces C_Qj (j from 1; runs with modes, whose camber line, drawn per snapshot, is the deformed one);
* ``/info`` a text legend.

Timelines: ``step`` (sequence: the solver step count) and ``time`` (duration: simulation time,
shown as seconds — one "second" is one time unit, c/U when non-dimensional).
"""

from __future__ import annotations

import math

import numpy as np

__all__ = [
    "APP_ID",
    "vortex_colors",
    "strength_scale",
    "FollowFrame",
    "log_static",
    "log_snapshot",
    "send_step_columns",
    "blueprint",
    "gust_scale",
    "gust_profile",
    "gust_field_at",
    "legend_text",
    "modal_series",
    "n_modes_of",
]

APP_ID = "ldvm_cosim"
WORLD = "world"
_GREY = np.array([120.0, 120.0, 120.0])
# (positive Γ, negative Γ) colours per kind: 0 = TEV, 1 = LEV
_SIGN_COLOURS = {
    0: (np.array([230.0, 40.0, 40.0]), np.array([40.0, 110.0, 240.0])),
    1: (np.array([255.0, 165.0, 0.0]), np.array([40.0, 220.0, 120.0])),
}
# Point radii and line widths in UI points (negative radii in Rerun: constant size on screen).
_RADIUS = {0: -2.0, 1: -3.5}
_LINE = -1.75
SERIES = {
    # entity: (label, colour)
    "plots/loads/cl": ("Cl", (230, 80, 80)),
    "plots/loads/cd": ("Cd", (80, 160, 240)),
    "plots/loads/cm": ("Cm", (120, 210, 90)),
    "plots/loads/ch": ("Ch", (230, 170, 60)),
    "plots/lesp/lesp": ("LESP", (220, 220, 220)),
    "plots/lesp/crit_pos": ("+LESP_crit", (200, 80, 200)),
    "plots/lesp/crit_neg": ("-LESP_crit", (200, 80, 200)),
    "plots/angles/alpha": ("alpha [deg]", (240, 120, 60)),
    "plots/angles/beta": ("beta [deg]", (90, 200, 220)),
    "plots/heave/h": ("h", (160, 140, 240)),
    "plots/gust/w": ("gust w at the LE", (110, 200, 255)),
}
#: The series that only recordings with a per-step gust have.
GUST_SERIES = "plots/gust/w"
_GUST_COLOUR = (110, 200, 255)
#: Length of the largest gust arrow of a run, in chords.
GUST_ARROW_CHORDS = 0.5


#: Colours of the modal series, mode j taking the (j-1)-th (cycled).
_MODE_COLOURS = ((240, 100, 160), (120, 220, 200), (250, 200, 90), (170, 130, 250), (140, 200, 90), (250, 140, 80))


def n_modes_of(config_dict: dict) -> int:
    """The number of camber modes of a run's configuration dictionary (0 without modes)."""
    return len(config_dict.get("modes") or ())


def modal_series(n_modes: int) -> dict:
    """``{entity: (label, colour)}`` of the series of ``n_modes`` modes: q_j and C_Qj, j from 1.

    Parameters
    ----------
    n_modes : int
        The number of modes (0: empty).

    Returns
    -------
    dict
        ``plots/modes/q_j`` (label ``q_j``) and ``plots/modal_forces/q_force_j`` (label ``C_Qj``).
    """
    out = {}
    for j in range(1, n_modes + 1):
        colour = _MODE_COLOURS[(j - 1) % len(_MODE_COLOURS)]
        out[f"plots/modes/q_{j}"] = (f"q_{j}", colour)
    for j in range(1, n_modes + 1):
        colour = _MODE_COLOURS[(j - 1) % len(_MODE_COLOURS)]
        out[f"plots/modal_forces/q_force_{j}"] = (f"C_Q{j}", colour)
    return out


def gust_scale(values) -> float:
    """The |w_g| drawn :data:`GUST_ARROW_CHORDS` chords long: the largest |w_g| (1 if there is none).

    Parameters
    ----------
    values : iterable of array_like
        Gust velocities [length/time]; non-finite values are ignored.

    Returns
    -------
    float
        The scale [length/time].
    """
    g = np.abs(np.concatenate([np.asarray(x, dtype=float).ravel() for x in values] or [np.empty(0)]))
    g = g[np.isfinite(g) & (g > 0)]
    return float(g.max()) if g.size else 1.0


def gust_profile(snap, x_lo: float, x_hi: float, spacing: float) -> tuple[np.ndarray, np.ndarray]:
    """The snapshot's gust field sampled every ``spacing`` from ``x_lo`` to ``x_hi`` (inertial X).

    Parameters
    ----------
    snap : WakeSnapshot or protobuf message
        With ``gust_x``, ``gust_w`` (the field's points) and ``gust_upstream``.
    x_lo, x_hi, spacing : float
        The sampled range and spacing [length].

    Returns
    -------
    X, w : ndarray
        The abscissae [length] and w_g there [length/time] (the solver's interpolation rule).
    """
    x = np.linspace(x_lo, x_hi, max(2, int(math.ceil((x_hi - x_lo) / spacing)) + 1))
    return x, gust_field_at(snap, x)


def gust_field_at(snap, x) -> np.ndarray:
    """w_g at inertial ``x`` from a snapshot's gust points (0 without them) [length/time]."""
    from ..aero.gust import GustHistory

    gx = np.asarray(getattr(snap, "gust_x", ()), dtype=np.float64)
    x = np.asarray(x, dtype=np.float64)
    if gx.size == 0:
        return np.zeros_like(x)
    gw = np.asarray(snap.gust_w, dtype=np.float64)
    history = GustHistory(np.zeros(gx.size), gx[::-1].copy(), gw[::-1].copy(), float(snap.gust_upstream), True)
    return history.velocity_at(x)


def strength_scale(gammas) -> float:
    """The |Γ| that gets full colour: the 95th percentile of |Γ| (1 if there is none).

    Parameters
    ----------
    gammas : iterable of array_like
        Circulations [length²/time]; non-finite and zero values are ignored.

    Returns
    -------
    float
        The scale [length²/time].
    """
    g = np.abs(np.concatenate([np.asarray(x, dtype=float).ravel() for x in gammas] or [np.empty(0)]))
    g = g[np.isfinite(g) & (g > 0)]
    return float(np.percentile(g, 95)) if g.size else 1.0


def vortex_colors(gamma: np.ndarray, kind: int, scale: float) -> np.ndarray:
    """RGBA uint8 colours of vortices of one ``kind`` (0 TEV, 1 LEV) with circulations ``gamma``.

    By sign (Γ > 0, clockwise: red TEVs, orange LEVs; Γ < 0: blue TEVs, green LEVs) and by strength:
    grey for |Γ| → 0, full colour from |Γ| = ``scale`` (blended with √(|Γ|/scale)).

    Parameters
    ----------
    gamma : ndarray
        Circulations [length²/time], clockwise positive.
    kind : int
        0 TEV, 1 LEV.
    scale : float
        The |Γ| that gets full colour (≤ 0: 1).

    Returns
    -------
    ndarray of uint8, shape (n, 4)
        The colours.
    """
    gamma = np.asarray(gamma, dtype=float)
    frac = np.sqrt(np.clip(np.abs(gamma) / (scale if scale > 0 else 1.0), 0.0, 1.0))[:, None]
    pos, neg = _SIGN_COLOURS[int(kind)]
    full = np.where(gamma[:, None] >= 0.0, pos, neg)
    rgb = _GREY + (full - _GREY) * frac
    out = np.empty((gamma.size, 4), dtype=np.uint8)
    out[:, :3] = np.clip(np.rint(rgb), 0, 255)
    out[:, 3] = 255
    return out


class FollowFrame:
    """x_ref(t) of a frame that follows the foil's mean translation (the foil moves in −x).

    x_ref = c0 − S(step), where S is the distance travelled, Σ u·dt over the recorded steps, and c0
    is chosen so that the leading edge sits on average at x' = 0 over the snapshots. The pitching and
    flapping motion therefore shows in the view, the steady translation does not.

    Parameters
    ----------
    steps : array_like of int
        The recorded solver steps.
    travelled : array_like of float
        S at those steps [length].
    c0 : float, optional
        [length].
    """

    def __init__(self, steps, travelled, c0: float = 0.0):
        self.steps = np.asarray(steps, dtype=np.int64)
        self.travelled = np.asarray(travelled, dtype=float)
        self.c0 = float(c0)

    @classmethod
    def from_recording(cls, rec) -> "FollowFrame":
        """The frame of a :class:`~.reader.Recording`.

        S from its ``u`` and ``dt`` columns, c0 from its snapshots.
        """
        st = rec.steps
        travelled = np.cumsum(st["u"] * st["dt"]) if st.n_rows else np.empty(0)
        frame = cls(st["step"] if st.n_rows else np.empty(0, np.int64), travelled)
        if len(rec.snapshots):
            le = [s.camber_x[0] + frame.distance(s.step) for s in rec.snapshots if s.camber_x.size]
            frame.c0 = float(np.mean(le)) if le else 0.0
        return frame

    def distance(self, step: int) -> float:
        """Distance travelled up to solver step ``step`` (0 before the first recorded step) [length]."""
        if self.steps.size == 0:
            return 0.0
        i = int(np.searchsorted(self.steps, step, side="right")) - 1
        return float(self.travelled[i]) if i >= 0 else 0.0

    def x_ref(self, step: int) -> float:
        """x_ref = c0 − S at solver step ``step`` [length]."""
        return self.c0 - self.distance(step)


def _fmt(v) -> str:
    """A float with four significant digits, anything else as ``str``."""
    return f"{v:.4g}" if isinstance(v, float) else str(v)


def legend_text(config_dict: dict, version: str | None, scales: dict) -> str:
    """Markdown legend: the run's main settings and what the colours mean.

    Parameters
    ----------
    config_dict : dict
        The run's ``SolverConfig`` as a dict.
    version : str or None
        The ldvm-cosim version that wrote it.
    scales : dict
        ``{kind: |Γ| of full colour}``.

    Returns
    -------
    str
        The legend.
    """
    lc = config_dict.get("lesp_crit")
    hinge = config_dict.get("hinge")
    lines = [
        f"**LDVM run** (ldvm-cosim {version or '?'}): foil {config_dict.get('foil', '?')}, "
        f"pivot x_p/c = {_fmt(config_dict.get('pivot', '?'))}, "
        f"hinge x_b/c = {_fmt(hinge) if hinge is not None else 'none'}, "
        f"LESP_crit = {_fmt(lc) if lc is not None else 'off'}, dt = {_fmt(config_dict.get('dt', '?'))}.",
        "**Wake** in a frame following the foil, z up. Small dots: TEVs, red Γ > 0 (clockwise), blue Γ < 0. "
        "Large dots: LEVs, orange Γ > 0, green Γ < 0. "
        f"Grey = weak; full colour from |Γ| = {scales.get(0, 1.0):.3g} (TEV), {scales.get(1, 1.0):.3g} (LEV). "
        "**Foil**: white; flap and hinge: yellow.",
    ]
    n_modes = n_modes_of(config_dict)
    if n_modes:
        kinds = ", ".join(str(m.get("kind", "?")) + (f" {m['n']}" if "n" in m else "") for m in config_dict["modes"])
        lines.append(f"**Flexible foil**: {n_modes} camber mode{'s' if n_modes != 1 else ''} ({kinds}); the camber "
                     "line drawn is the deformed one, η = c Σ q_j φ_j added (up). Plots: q_j, and the generalised "
                     "forces C_Qj = ∫ ΔC_p φ_j d(x/c).")
    if scales.get("gust") is not None:
        lines.append(f"**Gust** (light blue): the frozen field w_g(X) about z = 0 and, from the camber line, what "
                     f"each chord point meets; up for w_g > 0, |w_g| = {scales['gust']:.3g} drawn "
                     f"{GUST_ARROW_CHORDS:g} chord long.")
    return "\n\n".join(lines)


def log_static(stream, config_dict: dict, version: str | None, scales: dict, x_range=(-0.75, 6.0)) -> None:
    """Series styles, the z-up transform, the z = 0 reference line and the legend (all static).

    Rerun's 2-D views draw y downwards: the world is flipped so that z is up.

    Parameters
    ----------
    stream : rerun.RecordingStream
        Where to log.
    config_dict : dict
        The run's configuration.
    version : str or None
        The ldvm-cosim version.
    scales : dict
        ``{kind: |Γ| of full colour}``.
    x_range : tuple of float, optional
        The x' extent of the reference line [length].
    """
    import rerun as rr

    # Rerun's 2-D views draw y downwards: flip the world so that z is up (hover shows true z).
    stream.log(WORLD, rr.Transform3D(scale=[1.0, -1.0, 1.0]), static=True)
    stream.log(f"{WORLD}/reference", rr.LineStrips2D([[[x_range[0], 0.0], [x_range[1], 0.0]]], colors=[(70, 70, 70)],
                                                      radii=-0.75, draw_order=0.0), static=True)
    for path, (label, colour) in (SERIES | modal_series(n_modes_of(config_dict))).items():
        width = 1.0 if "crit" in path else 2.0
        stream.log(path, rr.SeriesLines(names=label, colors=[colour], widths=width), static=True)
    stream.log("info", rr.TextDocument(legend_text(config_dict, version, scales), media_type=rr.MediaType.MARKDOWN),
               static=True)


def set_time(stream, step: int, t: float) -> None:
    """Set the ``step`` (sequence) and ``time`` (duration) timelines of ``stream``."""
    stream.set_time("step", sequence=int(step))
    stream.set_time("time", duration=float(t))


def log_snapshot(stream, snap, x_ref: float, scales: dict) -> None:
    """Log one wake snapshot (any object with the fields of :class:`.reader.WakeSnapshot`).

    Parameters
    ----------
    stream : rerun.RecordingStream
        Where to log.
    snap : WakeSnapshot
        The snapshot.
    x_ref : float
        The frame's x_ref at the snapshot [length] (x' = x − x_ref).
    scales : dict
        ``{kind: |Γ| of full colour}``.
    """
    import rerun as rr

    set_time(stream, snap.step, snap.t)
    cx = np.asarray(snap.camber_x) - x_ref
    cz = np.asarray(snap.camber_z)
    fx = np.asarray(snap.flap_x) - x_ref
    fz = np.asarray(snap.flap_z)
    if fx.size:
        n_fore = int(np.count_nonzero(np.hypot(cx - cx[0], cz - cz[0]) <= math.hypot(fx[0] - cx[0], fz[0] - cz[0])))
        fore = np.column_stack([np.concatenate([cx[:n_fore], fx[:1]]), np.concatenate([cz[:n_fore], fz[:1]])])
        stream.log(f"{WORLD}/foil/camber", rr.LineStrips2D([fore], colors=[(235, 235, 235)], radii=_LINE,
                                                             draw_order=30.0))
        stream.log(f"{WORLD}/foil/flap", rr.LineStrips2D([np.column_stack([fx, fz])], colors=[(250, 210, 40)],
                                                           radii=_LINE, draw_order=31.0))
        stream.log(f"{WORLD}/foil/hinge", rr.Points2D([[fx[0], fz[0]]], colors=[(250, 210, 40)],
                                                        radii=-3.5, draw_order=32.0))
    else:
        stream.log(f"{WORLD}/foil/camber", rr.LineStrips2D([np.column_stack([cx, cz])], colors=[(235, 235, 235)],
                                                             radii=_LINE, draw_order=30.0))
    if len(getattr(snap, "gust_x", ())) and np.asarray(snap.camber_x).size:
        _log_gust(stream, snap, x_ref, scales)
    kind = np.asarray(snap.kind)
    x = np.asarray(snap.x) - x_ref
    z = np.asarray(snap.z)
    gamma = np.asarray(snap.gamma)
    for k, name in ((0, "tev"), (1, "lev")):
        sel = kind == k
        stream.log(
            f"{WORLD}/wake/{name}",
            rr.Points2D(np.column_stack([x[sel], z[sel]]), colors=vortex_colors(gamma[sel], k, scales.get(k, 1.0)),
                        radii=_RADIUS[k], draw_order=10.0 + k),
        )


def _log_gust(stream, snap, x_ref: float, scales: dict) -> None:
    """The gust field of a snapshot: its profile about z = 0 over the chord and the wake, and arrows.

    From half a chord ahead of the leading edge to a quarter chord beyond the farthest of the
    trailing edge and the free vortices; the arrows every tenth of a chord, the profile forty points a
    chord; and at every fifth chord node the gust that node meets, from the camber line.
    """
    import rerun as rr

    cx = np.asarray(snap.camber_x, dtype=np.float64)
    cz = np.asarray(snap.camber_z, dtype=np.float64)
    chord = float(math.hypot(cx[-1] - cx[0], cz[-1] - cz[0])) or 1.0
    k = GUST_ARROW_CHORDS * chord / (scales.get("gust") or 1.0)  # length per unit of w_g
    wake_x = np.asarray(snap.x, dtype=np.float64)
    x_hi = max(float(cx.max()), float(wake_x.max()) if wake_x.size else -math.inf) + 0.25 * chord
    x_lo = float(cx.min()) - 0.5 * chord
    xs, ws = gust_profile(snap, x_lo, x_hi, chord / 40.0)
    stream.log(f"{WORLD}/gust/profile", rr.LineStrips2D([np.column_stack([xs - x_ref, k * ws])], colors=[_GUST_COLOUR],
                                                         radii=-1.0, draw_order=5.0))
    xa, wa = gust_profile(snap, x_lo, x_hi, chord / 10.0)
    stream.log(f"{WORLD}/gust/arrows", rr.Arrows2D(origins=np.column_stack([xa - x_ref, np.zeros_like(xa)]),
                                                   vectors=np.column_stack([np.zeros_like(wa), k * wa]),
                                                   colors=[_GUST_COLOUR], radii=-0.75, draw_order=4.0))
    nodes = np.arange(0, cx.size, 5)
    wn = gust_field_at(snap, cx[nodes])
    stream.log(f"{WORLD}/gust/chord", rr.Arrows2D(origins=np.column_stack([cx[nodes] - x_ref, cz[nodes]]),
                                                  vectors=np.column_stack([np.zeros_like(wn), k * wn]),
                                                  colors=[_GUST_COLOUR], radii=-1.0, draw_order=33.0))


def send_step_columns(stream, steps, lesp_crit) -> None:
    """All the time series at once (``steps``: a mapping of numpy columns like ``Recording.steps``).

    Angles are sent in degrees; ±LESP_crit only when ``lesp_crit`` is given.

    Parameters
    ----------
    stream : rerun.RecordingStream
        Where to send.
    steps : mapping of ndarray
        The step columns.
    lesp_crit : float or None
        The critical LESP.
    """
    import rerun as rr

    n = len(steps["step"])
    if n == 0:
        return
    indexes = [rr.TimeColumn("step", sequence=np.asarray(steps["step"], dtype=np.int64)),
               rr.TimeColumn("time", duration=np.asarray(steps["t"], dtype=np.float64))]
    series = {
        "plots/loads/cl": steps["cl"], "plots/loads/cd": steps["cd"],
        "plots/loads/cm": steps["cm"], "plots/loads/ch": steps["ch"],
        "plots/lesp/lesp": steps["lesp"],
        "plots/angles/alpha": np.degrees(steps["alpha"]), "plots/angles/beta": np.degrees(steps["beta"]),
        "plots/heave/h": steps["h"],
    }
    if "gust" in list(steps):
        series[GUST_SERIES] = steps["gust"]
    j = 1
    while f"q_{j}" in steps:  # the modal columns, q_j and C_Qj (none without modes)
        series[f"plots/modes/q_{j}"] = steps[f"q_{j}"]
        series[f"plots/modal_forces/q_force_{j}"] = steps[f"q_force_{j}"]
        j += 1
    if lesp_crit is not None:
        series["plots/lesp/crit_pos"] = np.full(n, float(lesp_crit))
        series["plots/lesp/crit_neg"] = np.full(n, -float(lesp_crit))
    for path, values in series.items():
        stream.send_columns(path, indexes=indexes, columns=rr.Scalars.columns(scalars=np.asarray(values, dtype=float)))


def blueprint(x_range=(-0.75, 6.0), z_range=(-1.5, 1.5), gust: bool = False, modes: bool = False):
    """The default layout: the wake view and the legend on top, the plots in a grid below.

    Parameters
    ----------
    x_range, z_range : tuple of float, optional
        The wake view's initial ranges [length].
    gust : bool, optional
        Whether to add the plot of the gust at the leading edge.
    modes : bool, optional
        Whether to add the plots of the modal coordinates q_j and of the generalised forces C_Qj.

    Notes
    -----
    The grid has two columns for the four plots of every run, three when a gust or modes add more.

    Returns
    -------
    rerun.blueprint.Blueprint
        The layout.
    """
    import rerun.blueprint as rrb

    plots = [
        rrb.TimeSeriesView(name="Loads: Cl, Cd, Cm, Ch", origin="/plots/loads"),
        rrb.TimeSeriesView(name="LESP and ±LESP_crit", origin="/plots/lesp"),
        rrb.TimeSeriesView(name="Pitch α and flap β [deg]", origin="/plots/angles"),
        rrb.TimeSeriesView(name="Heave h", origin="/plots/heave"),
    ]
    if gust:
        plots.append(rrb.TimeSeriesView(name="Gust w at the leading edge", origin="/plots/gust"))
    if modes:
        plots.append(rrb.TimeSeriesView(name="Modal coordinates q_j", origin="/plots/modes"))
        plots.append(rrb.TimeSeriesView(name="Generalised forces C_Qj", origin="/plots/modal_forces"))
    return rrb.Blueprint(
        rrb.Vertical(
            rrb.Horizontal(
                rrb.Spatial2DView(
                    name="Foil and wake (frame following the foil, z up)",
                    origin="/",
                    contents=[f"/{WORLD}/**"],
                    visual_bounds=rrb.VisualBounds2D(x_range=list(x_range), y_range=[-z_range[1], -z_range[0]]),
                ),
                rrb.TextDocumentView(name="Legend", origin="/info"),
                column_shares=[5, 1],
            ),
            rrb.Grid(*plots, grid_columns=3 if len(plots) > 4 else 2),
            row_shares=[1, 1],
        ),
        rrb.TimePanel(timeline="time", state="collapsed", play_state="following"),
        rrb.SelectionPanel(state="hidden"),
        rrb.BlueprintPanel(state="hidden"),
        collapse_panels=True,
    )
