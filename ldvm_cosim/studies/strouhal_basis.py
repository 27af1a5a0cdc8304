"""The Strouhal number's width A: the heave's 2 h0 against the trailing edge's excursion.

Anderson et al. (1998) give St = f A / U with A the width of the wake. Read as A = 2 h0 (the nominal
reading, and the 2016 flap study's), the second case (h0/c = 0.25, α0 = 15°, ψ = 90°) comes out with
twice the paper's CT and CP; read as the trailing edge's peak-to-peak excursion (heave and pitch
together, :func:`ldvm_cosim.motion.trailing_edge_excursion`), the LDVM reproduces the paper's
experiment and inviscid model in CT, CP and η together. For h0/c = 0.75 the two readings differ by a
few per cent only. This module compares the two from the sweep tables of ``anderson_headline.toml``
(heave basis) and ``anderson_te_headline.toml`` / ``anderson_te.toml`` (trailing-edge basis).
"""

from __future__ import annotations

import math

import numpy as np

from ..motion import anderson
from ..sweep import ResultsTable
from .anderson import good_runs, runs_of
from .plotting import LEV_LABEL, error_bars, pyplot, save
from .reference import CASES, AndersonCase, ReferenceData, load_reference

__all__ = ["headline_point", "basis_rows", "basis_figure"]


def headline_point(table: ResultsTable, case: AndersonCase, lesp_crit=None) -> dict | None:
    """CT, CP, η of the run at the case's headline St.

    Parameters
    ----------
    table : ResultsTable
        The sweep results.
    case : AndersonCase
        The case.
    lesp_crit : float or None, optional
        The LEV setting of the run (None: LEV shedding off); α0 is the max. angle of attack.

    Returns
    -------
    dict or None
        ``ct``, ``cp``, ``eta`` and ``n_lev`` of the run, or None if the table has no good run there.
    """
    good, _ = good_runs(table)
    sel = runs_of(good, case, "max_aoa", lesp_crit).where(**{"motion.strouhal": case.headline_st})
    if not len(sel):
        return None
    r = sel.rows()[0]
    return {"ct": float(r["ct"]), "cp": float(r["cp"]), "eta": float(r["eta"]), "n_lev": int(r["n_lev"])}


def _theta0_deg(case: AndersonCase, basis: str, pivot: float = 1 / 3) -> float:
    """The pitch amplitude θ0 [deg] of a case at its headline St on the Strouhal ``basis``."""
    kin = anderson(case.h0, math.radians(case.alpha0_deg), math.radians(case.psi_deg), case.headline_st,
                   strouhal_basis=basis, pivot=pivot)
    return math.degrees(kin.theta0)


def basis_rows(heave: ResultsTable, te: ResultsTable, lesp_crit=None, ref: ReferenceData | None = None,
               cases=CASES[1:]) -> list[dict]:
    """Per case at its headline St: θ0 and (CT, CP, η) on both bases, and the reference values.

    Parameters
    ----------
    heave, te : ResultsTable
        The sweep results on the heave basis (A = 2 h0) and on the trailing-edge basis.
    lesp_crit : float or None, optional
        The LEV shedding setting of the runs (None: off).
    ref : ReferenceData, optional
        The digitisation; :func:`load_reference` by default.
    cases : sequence of AndersonCase, optional
        The cases (by default all but the first).

    Returns
    -------
    list of dict
        Per case: ``case``, ``st``, ``experiment`` and ``inviscid_numerical`` (dicts of ``ct``,
        ``cp``, ``eta``: the experiment's and the paper's inviscid model's), ``heave`` and
        ``trailing_edge`` (:func:`headline_point` of each basis), ``theta0_heave`` and
        ``theta0_trailing_edge`` [deg].
    """
    ref = ref or load_reference()
    out = []
    for case in cases:
        row = {"case": case, "st": case.headline_st}
        for src in ("experiment", "inviscid_numerical"):
            row[src] = {q: ref.at(case, Q, src, case.headline_st) for q, Q in (("ct", "CT"), ("cp", "CP"), ("eta", "eta"))}
        for basis, table in (("heave", heave), ("trailing_edge", te)):
            row[basis] = headline_point(table, case, lesp_crit)
            row[f"theta0_{basis}"] = _theta0_deg(case, basis)
        out.append(row)
    return out


def basis_figure(heave: ResultsTable, te: ResultsTable, path, lesp_values=(None,), ref: ReferenceData | None = None,
                 cases=CASES[1:]):
    """CT, CP, η against St on the two Strouhal bases (rows: cases; columns: quantities).

    The experiment, the paper's inviscid model, and the LDVM (α0 = max. angle of attack) on the heave
    and on the trailing-edge basis.

    Parameters
    ----------
    heave, te : ResultsTable
        The sweep results on the heave and on the trailing-edge basis.
    path : str or Path
        The figure file to write.
    lesp_values : sequence, optional
        LEV settings drawn (the first solid, the others dashed).
    ref : ReferenceData, optional
        The digitisation; :func:`load_reference` by default.
    cases : sequence of AndersonCase, optional
        The cases (by default all but the first).

    Returns
    -------
    Path
        The written figure.
    """
    ref = ref or load_reference()
    gh, _ = good_runs(heave)
    gt, _ = good_runs(te)
    plt = pyplot()
    fig, axes = plt.subplots(len(cases), 3, figsize=(13, 3.3 * len(cases)), squeeze=False)
    for row, case in zip(axes, cases):
        for ax, q, col in zip(row, ("CT", "CP", "eta"), ("ct", "cp", "eta")):
            for src, style in (("experiment", dict(color="k", marker="o", ls="none", ms=6, label="experiment")),
                               ("inviscid_numerical", dict(color="0.45", marker="s", mfc="none", ls="none", ms=6,
                                                           label="Anderson inviscid numerical"))):
                x, y = ref.curve(case, q, src)
                ax.plot(x, y, **style)
            for j, lc in enumerate(lesp_values):
                ls = "-" if j == 0 else "--"
                for table, color, name in ((gh, "tab:blue", "A = 2 h0"), (gt, "tab:red", "A = TE excursion")):
                    runs = runs_of(table, case, "max_aoa", lc)
                    if len(runs):
                        ax.plot(runs["motion.strouhal"], runs[col], marker="o", color=color, ls=ls,
                                mfc="white" if j else None, label=f"LDVM, {name}, {LEV_LABEL(lc)}")
                        error_bars(ax, runs["motion.strouhal"], runs, col, color=color)
            ax.axvline(case.headline_st, color="0.6", lw=0.8, ls=":")
            ax.set_xlim(0, 0.52)
            ax.set_xlabel("St = f A / U")
            ax.set_title(f"{case.title}: " + {"CT": "CT", "CP": "CP", "eta": "η"}[q])
            if q == "eta":
                ax.set_ylim(0, 1.05)
            else:
                _, v = ref.curve(case, q, "experiment")
                ax.set_ylim(0, 2.2 * float(np.max(v)))
    handles, labels = axes[0, 2].get_legend_handles_labels()
    fig.legend(handles, labels, loc="lower center", ncol=3, bbox_to_anchor=(0.5, -0.05), frameon=False)
    fig.suptitle("Anderson et al. (1998), α0 = max. angle of attack: the Strouhal width A as 2 h0 or as the "
                 "trailing edge's excursion", y=1.0)
    fig.tight_layout()
    return save(fig, path)
