"""The digitised data of Anderson et al. (1998) and the four cases with their headline points.

:func:`load_reference` reads ``ldvm_cosim/data/anderson1998_digitized.csv`` (provenance in
``ldvm_cosim/data/README.md``): CT, CP and η against St for each case, from the experiment, the paper's
inviscid numerical model and its linear theory. :data:`CASES` are the four kinematic cases (docs/studies/anderson.md),
each with the headline point of the study (the experiment's St at which the efficiency is quoted).

The first case (α0 = 5°) is labelled h0/c = 0.25 in the digitisation; linear theory reproduces its
linear-theory curve only with h0/c = 0.75 (see :mod:`ldvm_cosim.studies.anderson`), so the comparison
runs it at 0.75 (``h0``) and keeps the label (``h0_label``) to find its data.
"""

from __future__ import annotations

import csv
import math
from dataclasses import dataclass
from importlib.resources import files

import numpy as np

__all__ = ["AndersonCase", "CASES", "ReferenceData", "load_reference", "SOURCES", "QUANTITIES"]

SOURCES = ("experiment", "inviscid_numerical", "linear_theory")
QUANTITIES = ("CT", "CP", "eta")


@dataclass(frozen=True)
class AndersonCase:
    """One kinematic case of Anderson et al. (1998).

    The pivot is c/3 for every case.

    Attributes
    ----------
    name : str
        The case's name.
    h0 : float
        Heave amplitude h0/c, as run.
    alpha0_deg : float
        α0 [deg].
    psi_deg : float
        ψ, the phase of the pitch ahead of the heave [deg].
    headline_st : float
        The headline Strouhal number, at which the experiment's efficiency is compared.
    h0_label : float or None
        h0/c as labelled in the data, if different from ``h0``.
    """

    name: str
    h0: float
    alpha0_deg: float
    psi_deg: float
    headline_st: float
    h0_label: float | None = None

    @property
    def label_h0(self) -> float:
        """h0/c as labelled in the data (``h0_label``, else ``h0``)."""
        return self.h0 if self.h0_label is None else self.h0_label

    @property
    def title(self) -> str:
        """A figure title: h0/c (with its data label if different), α0 and ψ [deg]."""
        note = f" (labelled {self.h0_label:g} in the data)" if self.h0_label not in (None, self.h0) else ""
        return f"h0/c = {self.h0:g}{note}, α0 = {self.alpha0_deg:g}°, ψ = {self.psi_deg:g}°"

    def key(self) -> tuple[float, float, float]:
        """(h0_c, alpha0_deg, psi_deg) of the data file.

        Returns
        -------
        tuple of float
            The key of the case's rows in the digitisation (h0 as labelled there).
        """
        return (self.label_h0, self.alpha0_deg, self.psi_deg)


CASES = (
    AndersonCase("case1", 0.75, 5.0, 90.0, 0.283, h0_label=0.25),
    AndersonCase("case2", 0.25, 15.0, 90.0, 0.254),
    AndersonCase("case3", 0.75, 15.0, 90.0, 0.27),
    AndersonCase("case4", 0.75, 15.0, 75.0, 0.355),
)


class ReferenceData:
    """The digitised points: ``curve(case, "eta", "experiment") -> (St, value)`` sorted by St.

    Parameters
    ----------
    rows : list of dict
        One dict per point: ``h0_c``, ``alpha0_deg``, ``psi_deg``, ``quantity``, ``source``, ``St``,
        ``value``.
    """

    def __init__(self, rows: list[dict]):
        self.rows = rows

    def curve(self, case: AndersonCase | tuple, quantity: str, source: str) -> tuple[np.ndarray, np.ndarray]:
        """One digitised curve, sorted by St.

        Parameters
        ----------
        case : AndersonCase or tuple of float
            The case, or its key (h0_c, alpha0_deg, psi_deg).
        quantity : str
            One of :data:`QUANTITIES` (``CT``, ``CP``, ``eta``).
        source : str
            One of :data:`SOURCES` (``experiment``, ``inviscid_numerical``, ``linear_theory``).

        Returns
        -------
        st, value : ndarray
            The Strouhal numbers and the values.

        Raises
        ------
        ValueError
            If ``quantity`` or ``source`` is unknown, or the data has no such points.
        """
        if quantity not in QUANTITIES:
            raise ValueError(f"reference: quantity = {quantity!r}: must be one of {QUANTITIES}")
        if source not in SOURCES:
            raise ValueError(f"reference: source = {source!r}: must be one of {SOURCES}")
        key = case.key() if isinstance(case, AndersonCase) else tuple(float(v) for v in case)
        pts = sorted((r["St"], r["value"]) for r in self.rows
                     if (r["h0_c"], r["alpha0_deg"], r["psi_deg"]) == key
                     and r["quantity"] == quantity and r["source"] == source)
        if not pts:
            raise ValueError(f"reference: no {source} {quantity} points for case {key}")
        st, v = zip(*pts)
        return np.array(st), np.array(v)

    def at(self, case: AndersonCase, quantity: str, source: str, st: float) -> float:
        """Linear interpolation of a digitised curve at ``st`` (NaN outside its range).

        Parameters
        ----------
        case : AndersonCase
            The case.
        quantity, source : str
            As for :meth:`curve`.
        st : float
            The Strouhal number.

        Returns
        -------
        float
            The interpolated value, NaN outside the curve's St range (with a 1e-9 margin).
        """
        x, y = self.curve(case, quantity, source)
        if st < x[0] - 1e-9 or st > x[-1] + 1e-9:
            return math.nan
        return float(np.interp(st, x, y))


def load_reference() -> ReferenceData:
    """Read the shipped digitisation of Anderson et al. (1998).

    Returns
    -------
    ReferenceData
        The points of ``ldvm_cosim/data/anderson1998_digitized.csv``.
    """
    text = (files("ldvm_cosim") / "data" / "anderson1998_digitized.csv").read_text()
    rows = []
    for r in csv.DictReader(text.splitlines()):
        rows.append({"h0_c": float(r["h0_c"]), "alpha0_deg": float(r["alpha0_deg"]),
                     "psi_deg": float(r["psi_deg"]), "quantity": r["quantity"], "source": r["source"],
                     "St": float(r["St"]), "value": float(r["value"])})
    return ReferenceData(rows)
