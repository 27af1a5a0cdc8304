"""The Anderson et al. (1998) recreation: LDVM, linear theory and the digitised data, per case.

Input: results tables of the sweeps in ``examples/sweeps/anderson*.toml`` (one row per run, columns of
:mod:`ldvm_cosim.sweep.evaluate`). Output: figures (CT, CP, η against St per case, as the paper's)
and the tables of the study, as Markdown.

Runs whose loads spiked (``load_spike`` > :data:`ldvm_cosim.sweep.SPIKE_LIMIT`: a singular step in
the LEV shedding) are left out of figures and tables and counted.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..sweep import SPIKE_LIMIT, ResultsTable
from .linear import anderson_linear
from .plotting import READING_LABEL, error_bars, pyplot, save
from .reference import CASES, AndersonCase, ReferenceData, load_reference

__all__ = ["runs_of", "good_runs", "headline_rows", "lesp_scores", "best_lesp", "max_angle_of_attack", "case_figure",
           "label_check", "label_figure", "foil_identity", "eta_2016", "markdown_table", "LDVM_STYLE"]

LDVM_STYLE = {"max_aoa": dict(color="tab:blue"), "pitch_amplitude": dict(color="tab:orange")}


def eta_2016(table: ResultsTable) -> np.ndarray:
    """η with the 2016 study's power integral (+Cm α̇).

    Parameters
    ----------
    table : ResultsTable
        The sweep results (columns ``ct``, ``cp_heave``, ``cp_pitch``, ``cp_flap``).

    Returns
    -------
    ndarray
        CT / (CP_heave − CP_pitch + CP_flap), per row (inf or NaN where that power is 0).
    """
    cp = table["cp_heave"] - table["cp_pitch"] + table["cp_flap"]
    with np.errstate(divide="ignore", invalid="ignore"):
        return table["ct"] / cp


def good_runs(table: ResultsTable) -> tuple[ResultsTable, int]:
    """The finished runs without load spikes, and how many were left out.

    Parameters
    ----------
    table : ResultsTable
        The sweep results.

    Returns
    -------
    good : ResultsTable
        The rows with status ``ok`` and ``load_spike`` <= :data:`ldvm_cosim.sweep.SPIKE_LIMIT`.
    n_spiked : int
        The number of finished runs left out for a load spike.
    """
    ok = table.where(status="ok")
    bad = ok["load_spike"] > SPIKE_LIMIT
    return ok.where(~bad), int(bad.sum())


def runs_of(table: ResultsTable, case: AndersonCase, reading: str, lesp_crit, h0: float | None = None,
            foil: str | None = None) -> ResultsTable:
    """The rows of one case, reading and LESP_crit, sorted by St.

    Parameters
    ----------
    table : ResultsTable
        The sweep results.
    case : AndersonCase
        The case.
    reading : str
        How α0 is read (``max_aoa`` or ``pitch_amplitude``).
    lesp_crit : float or None
        The LEV setting (None: LEV shedding off).
    h0 : float, optional
        h0/c of the runs; the case's by default.
    foil : str, optional
        The foil, when the table has a ``solver.foil`` column (None selects the rows without one).

    Returns
    -------
    ResultsTable
        The selected rows, sorted by ``motion.strouhal``.
    """
    sel = table.where(**{"motion.h0": case.h0 if h0 is None else h0, "motion.alpha0_deg": case.alpha0_deg,
                         "motion.psi_deg": case.psi_deg, "motion.reading": reading,
                         "solver.lesp_crit": lesp_crit})
    if foil is not None or "solver.foil" in sel:
        sel = sel.where(**{"solver.foil": foil})
    return sel.sort("motion.strouhal") if len(sel) else sel


@dataclass(frozen=True)
class HeadlineRow:
    """η at one case's headline St: LDVM, the 2016 power, linear theory and the experiment.

    Attributes
    ----------
    case : AndersonCase
        The case.
    st : float
        The headline Strouhal number.
    eta_exp : float
        The experiment's η there.
    eta : dict
        (reading, lesp_crit) -> η.
    eta_2016 : dict
        (reading, lesp_crit) -> η with the +Cm α̇ power.
    n_lev : dict
        (reading, lesp_crit) -> number of LEVs shed.
    linear : dict
        reading -> linear-theory η.
    """
    case: AndersonCase
    st: float
    eta_exp: float
    eta: dict            # (reading, lesp_crit) -> η
    eta_2016: dict       # (reading, lesp_crit) -> η with the +Cm α̇ power
    n_lev: dict
    linear: dict         # reading -> linear-theory η


def headline_rows(table: ResultsTable, ref: ReferenceData | None = None, cases=CASES) -> list[HeadlineRow]:
    """η at each case's headline St, for every (reading, LESP_crit) in the table, with the experiment.

    Parameters
    ----------
    table : ResultsTable
        The sweep results.
    ref : ReferenceData, optional
        The digitisation; :func:`load_reference` by default.
    cases : sequence of AndersonCase, optional
        The cases.

    Returns
    -------
    list of HeadlineRow
        One row per case.
    """
    ref = ref or load_reference()
    good, _ = good_runs(table)
    out = []
    for case in cases:
        sel = good.where(**{"motion.h0": case.h0, "motion.alpha0_deg": case.alpha0_deg,
                            "motion.psi_deg": case.psi_deg, "motion.strouhal": case.headline_st})
        eta, e16, nlev = {}, {}, {}
        e16_all = eta_2016(sel) if len(sel) else np.array([])
        for i, r in enumerate(sel.rows()):
            key = (r["motion.reading"], r.get("solver.lesp_crit"))
            eta[key], e16[key], nlev[key] = r["eta"], float(e16_all[i]), r["n_lev"]
        lin = {rd: anderson_linear(case.h0, case.alpha0_deg, case.psi_deg, case.headline_st, rd).eta
               for rd in ("max_aoa", "pitch_amplitude")}
        out.append(HeadlineRow(case, case.headline_st, ref.at(case, "eta", "experiment", case.headline_st),
                               eta, e16, nlev, lin))
    return out


def lesp_scores(rows: list[HeadlineRow], cases=("case2", "case3", "case4")) -> dict:
    """Per (reading, LESP_crit): the largest and the mean |η − η_exp| over the named cases' headline points.

    Parameters
    ----------
    rows : list of HeadlineRow
        The headline rows.
    cases : tuple of str, optional
        The cases' names (the three α0 = 15° cases by default).

    Returns
    -------
    dict
        (reading, lesp_crit) -> {"max": float, "mean": float}, for the keys present at every named case.
    """
    keys = set()
    for r in rows:
        keys |= set(r.eta)
    out = {}
    for key in keys:
        errs = [abs(r.eta[key] - r.eta_exp) for r in rows if r.case.name in cases and key in r.eta]
        if len(errs) == len(cases):
            out[key] = {"max": max(errs), "mean": float(np.mean(errs))}
    return out


def best_lesp(scores: dict, reading: str = "max_aoa", shedding: list[HeadlineRow] | None = None):
    """The LESP_crit with the smallest mean error under ``reading`` (None: LEV off).

    Given the headline rows as ``shedding``, only values that shed LEVs at one of the α0 = 15° points
    at least are candidates. Ties go to the lower value.

    Parameters
    ----------
    scores : dict
        The result of :func:`lesp_scores`.
    reading : str, optional
        How α0 is read.
    shedding : list of HeadlineRow, optional
        The headline rows, to keep only the values that shed LEVs.

    Returns
    -------
    float or None
        The best LESP_crit.
    """
    def sheds(lc):
        """Whether LESP_crit ``lc`` sheds LEVs at one of the α0 = 15° headline points at least."""
        return any(r.n_lev.get((reading, lc), 0) > 0 for r in shedding if r.case.name != "case1")

    cands = {k[1]: v for k, v in scores.items()
             if k[0] == reading and (shedding is None or (k[1] is not None and sheds(k[1])))}
    return min(cands, key=lambda lc: (round(cands[lc]["mean"], 6), -1 if lc is None else lc))


def max_angle_of_attack(case: AndersonCase, st: float, reading: str) -> float:
    """Amplitude [deg] of the harmonic angle of attack θ0 sin(ωt + ψ) − arctan(πSt) cos ωt.

    Parameters
    ----------
    case : AndersonCase
        The case.
    st : float
        The Strouhal number.
    reading : str
        How α0 is read (see :func:`ldvm_cosim.motion.anderson`).

    Returns
    -------
    float
        |θ0 e^{iψ} − i arctan(πSt)| [deg].
    """
    from ..motion import anderson as _anderson

    kin = _anderson(case.h0, math.radians(case.alpha0_deg), math.radians(case.psi_deg), st, reading=reading,
                    strouhal_basis="heave")
    a = math.atan(math.pi * st)
    return math.degrees(abs(kin.theta0 * np.exp(1j * kin.psi) - 1j * a))


def _ldvm_series(ax, runs: ResultsTable, column: str, label: str, **style):
    """An LDVM series against St, with ± one standard error where the table has it."""
    if len(runs):
        (line,) = ax.plot(runs["motion.strouhal"], runs[column], marker="o", label=label, **style)
        error_bars(ax, runs["motion.strouhal"], runs, column, color=line.get_color(), alpha=line.get_alpha() or 1.0)


def case_figure(table: ResultsTable, case: AndersonCase, path, lesp_values=(None,), ref: ReferenceData | None = None,
                readings=("max_aoa", "pitch_amplitude"), h0: float | None = None):
    """CT, CP and η against St for one case.

    The experiment, the paper's inviscid model and linear theory, this project's linear theory (both
    readings) and the LDVM (both readings, each LESP_crit). Linear-theory η outside [−0.2, 1.2] is left
    out (through feathering CP → 0 and η diverges).

    Parameters
    ----------
    table : ResultsTable
        The sweep results.
    case : AndersonCase
        The case.
    path : str or Path
        The figure file to write.
    lesp_values : sequence, optional
        LEV settings drawn (None: LEV off).
    ref : ReferenceData, optional
        The digitisation; :func:`load_reference` by default.
    readings : sequence of str, optional
        The α0 readings drawn.
    h0 : float, optional
        h0/c of the runs; the case's by default.

    Returns
    -------
    Path
        The written figure.
    """
    ref = ref or load_reference()
    good, _ = good_runs(table)
    plt = pyplot()
    fig, axes = plt.subplots(1, 3, figsize=(13, 3.9))
    run_h0 = case.h0 if h0 is None else h0
    st_fine = np.linspace(0.04, 0.5, 47)
    dashes = [(None, "-"), (None, "--"), (None, ":"), (None, "-.")]
    for ax, q, col in zip(axes, ("CT", "CP", "eta"), ("ct", "cp", "eta")):
        for src, style in (("experiment", dict(color="k", marker="o", ls="none", ms=6, label="experiment")),
                           ("inviscid_numerical", dict(color="0.45", marker="s", mfc="none", ls="none", ms=6,
                                                       label="Anderson inviscid numerical")),
                           ("linear_theory", dict(color="0.45", marker="x", ls=(0, (4, 2)), label="Anderson linear theory"))):
            try:
                x, y = ref.curve(case, q, src)
            except ValueError:
                continue
            ax.plot(x, y, **style)
        for rd, ls in zip(readings, ("-", "--")):
            lin = []
            for st in st_fine:
                try:
                    r = anderson_linear(run_h0, case.alpha0_deg, case.psi_deg, st, rd)
                    lin.append({"ct": r.ct, "cp": r.cp, "eta": r.eta}[col])
                except ValueError:
                    lin.append(math.nan)
            lin = np.array(lin)
            if col == "eta":  # through feathering CP → 0 and η diverges: leave that out
                lin[(lin < -0.2) | (lin > 1.2)] = np.nan
            ax.plot(st_fine, lin, color="0.15", lw=0.8, ls=ls, label=f"linear theory, {READING_LABEL[rd]}")
            for j, lc in enumerate(lesp_values):
                runs = runs_of(good, case, rd, lc, h0=run_h0)
                _ldvm_series(ax, runs, col, f"LDVM, {READING_LABEL[rd]}, " + ("LEV off" if lc is None else f"LESP_crit {lc:g}"),
                             color=LDVM_STYLE[rd]["color"], ls=dashes[j % 4][1], alpha=1.0 - 0.25 * j, mfc="white" if j else None)
        ax.axvline(case.headline_st, color="0.6", lw=0.8, ls=":")
        ax.set_xlabel("St = 2 f h0 / U")
        ax.set_title({"CT": "thrust coefficient CT", "CP": "power coefficient CP", "eta": "efficiency η"}[q])
        ax.set_xlim(0, 0.52)
    for ax, q in zip(axes[:2], ("CT", "CP")):
        _fit_ylim(ax, ref, case, q)
    axes[2].set_ylim(0, 1.05)
    fig.suptitle(f"Anderson et al. (1998), {case.title}, pivot c/3; run at h0/c = {run_h0:g}", y=1.0)
    handles, labels = axes[2].get_legend_handles_labels()
    fig.legend(handles, labels, loc="lower center", ncol=3, bbox_to_anchor=(0.5, -0.2), frameon=False)
    fig.tight_layout()
    return save(fig, path)


def _fit_ylim(ax, ref: ReferenceData, case: AndersonCase, quantity: str) -> None:
    """y range: the data comfortably, the model curves up to 2.5× the data's largest value."""
    data = 0.0
    for src in ("experiment", "inviscid_numerical"):
        st, v = ref.curve(case, quantity, src)
        data = max(data, float(np.max(v[st <= 0.52])))
    curves = [np.asarray(line.get_ydata(), dtype=float) for line in ax.lines if len(line.get_ydata()) > 2]
    model = max((float(np.nanmax(y)) for y in curves), default=data)
    lo = min(0.0, min((float(np.nanmin(y)) for y in curves), default=0.0))
    ax.set_ylim(max(lo, -0.5 * data), max(1.3 * data, min(model * 1.05, 2.5 * data)))


def label_check(case: AndersonCase, h0_values=(0.25, 0.75), ref: ReferenceData | None = None,
                st_max: float | None = None) -> dict:
    """Mean relative deviation of this project's linear theory from the paper's linear-theory points.

    α0 is read as the maximum angle of attack. Points where no pitch amplitude gives α0 (the 75° case
    at high St) are skipped.

    Parameters
    ----------
    case : AndersonCase
        The case.
    h0_values : sequence of float, optional
        The candidate h0/c.
    ref : ReferenceData, optional
        The digitisation; :func:`load_reference` by default.
    st_max : float, optional
        Only points with St <= ``st_max`` (all if None).

    Returns
    -------
    dict
        h0/c -> mean relative deviation over CT, CP and η (NaN without points).
    """
    ref = ref or load_reference()
    out = {}
    for h0 in h0_values:
        errs = []
        for q, attr in (("CT", "ct"), ("CP", "cp"), ("eta", "eta")):
            x, y = ref.curve(case, q, "linear_theory")
            for st, v in zip(x, y):
                if st_max is not None and st > st_max:
                    continue
                try:
                    r = anderson_linear(h0, case.alpha0_deg, case.psi_deg, float(st), "max_aoa")
                except ValueError:  # no pitch amplitude gives α0 there (the 75° case at high St)
                    continue
                errs.append(abs(getattr(r, attr) - v) / abs(v))
        out[h0] = float(np.mean(errs)) if errs else math.nan
    return out


def label_figure(table: ResultsTable, case: AndersonCase, path, ref: ReferenceData | None = None, h0_values=(0.25, 0.75)):
    """The first case under both h0/c labels.

    Linear theory and LDVM (LEV off, max. AoA reading) against the paper's linear theory, inviscid model
    and experiment.

    Parameters
    ----------
    table : ResultsTable
        The sweep results.
    case : AndersonCase
        The case.
    path : str or Path
        The figure file to write.
    ref : ReferenceData, optional
        The digitisation; :func:`load_reference` by default.
    h0_values : sequence of float, optional
        The candidate h0/c.

    Returns
    -------
    Path
        The written figure.
    """
    ref = ref or load_reference()
    good, _ = good_runs(table)
    plt = pyplot()
    fig, axes = plt.subplots(1, 3, figsize=(13, 3.7))
    st_fine = np.linspace(0.04, 0.5, 47)
    colours = {0.25: "tab:purple", 0.75: "tab:green"}
    for ax, q, col in zip(axes, ("CT", "CP", "eta"), ("ct", "cp", "eta")):
        for src, style in (("experiment", dict(color="k", marker="o", ls="none", ms=6, label="experiment")),
                           ("inviscid_numerical", dict(color="0.45", marker="s", mfc="none", ls="none", ms=6, label="Anderson inviscid numerical")),
                           ("linear_theory", dict(color="0.45", marker="x", ls=(0, (4, 2)), label="Anderson linear theory"))):
            x, y = ref.curve(case, q, src)
            ax.plot(x, y, **style)
        for h0 in h0_values:
            lin = [getattr(anderson_linear(h0, case.alpha0_deg, case.psi_deg, st, "max_aoa"), col) for st in st_fine]
            ax.plot(st_fine, lin, color=colours.get(h0, "tab:gray"), lw=0.9, label=f"linear theory, h0/c = {h0:g}")
            runs = runs_of(good, case, "max_aoa", None, h0=h0)
            _ldvm_series(ax, runs, col, f"LDVM LEV off, h0/c = {h0:g}", color=colours.get(h0, "tab:gray"), ls="--")
        ax.set_xlabel("St")
        ax.set_title({"CT": "CT", "CP": "CP", "eta": "η"}[q])
        ax.set_xlim(0, 0.52)
    axes[0].set_ylim(0, 0.8)
    axes[1].set_ylim(0, 1.6)
    axes[2].set_ylim(0, 1.05)
    fig.suptitle(f"Which h0/c is the first case? α0 = {case.alpha0_deg:g}°, ψ = {case.psi_deg:g}° (α0 as the max. AoA)", y=1.0)
    handles, labels = axes[2].get_legend_handles_labels()
    fig.legend(handles, labels, loc="lower center", ncol=4, bbox_to_anchor=(0.5, -0.14), frameon=False)
    fig.tight_layout()
    return save(fig, path)


def foil_identity(flat: ResultsTable, naca: ResultsTable) -> dict:
    """Pair the NACA 0012 runs with the flat-plate runs of equal parameters; the largest differences.

    The differences in CT, CP, η are taken separately for runs with and without LEV shedding (runs with
    load spikes left out).

    Parameters
    ----------
    flat, naca : ResultsTable
        The flat-plate and the NACA 0012 sweep results.

    Returns
    -------
    dict
        ``"without LEVs"`` and ``"with LEVs"`` -> {"n", "ct", "cp", "eta", "identical"}: pairs, largest
        absolute differences, and pairs identical in all three.
    """
    keys = ("motion.h0", "motion.alpha0_deg", "motion.psi_deg", "motion.strouhal", "motion.reading", "solver.lesp_crit")
    flat, naca = good_runs(flat)[0], good_runs(naca)[0]
    fl = {tuple(r.get(k) for k in keys): r for r in flat.rows()}
    out = {g: {"n": 0, "ct": 0.0, "cp": 0.0, "eta": 0.0, "identical": 0} for g in ("without LEVs", "with LEVs")}
    for r in naca.rows():
        f = fl.get(tuple(r.get(k) for k in keys))
        if f is None:
            continue
        group = out["with LEVs" if (r["n_lev"] or f["n_lev"]) else "without LEVs"]
        group["n"] += 1
        same = True
        for q in ("ct", "cp", "eta"):
            d = abs(r[q] - f[q])
            group[q] = max(group[q], d)
            same &= d == 0.0
        group["identical"] += int(same)
    return out


def markdown_table(header: list[str], rows: list[list]) -> str:
    """A Markdown table.

    Floats are written with 3 decimals (1 significant-digit scientific below 5e-4); None and NaN as "—".

    Parameters
    ----------
    header : list of str
        The column names.
    rows : list of list
        The cells.

    Returns
    -------
    str
        The table's lines.
    """
    def cell(v):
        """One cell's text."""
        if v is None:
            return "—"
        if isinstance(v, float):
            if math.isnan(v):
                return "—"
            return f"{v:.1e}" if 0 < abs(v) < 5e-4 else f"{v:.3f}"
        return str(v)

    lines = ["| " + " | ".join(header) + " |", "|" + "|".join("---" for _ in header) + "|"]
    lines += ["| " + " | ".join(cell(v) for v in r) + " |" for r in rows]
    return "\n".join(lines)
