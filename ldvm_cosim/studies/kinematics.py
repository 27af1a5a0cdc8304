"""Which kinematics the paper's own linear theory implies: data-free checks of the Anderson cases.

Anderson et al. (1998) plot, beside the experiment, the CT, CP and η of their linear theory. That
theory is Garrick's (1936); this project's (:func:`ldvm_cosim.studies.linear.anderson_linear`) is the
same theory, so whatever separates the two curves is the kinematics put in: h0/c, the Strouhal
width A and the pitch amplitude θ0 that α0 stands for. These checks compute this project's linear
theory under each candidate and measure its misfit to the paper's linear-theory points
(``linear_theory`` in ``ldvm_cosim/data/anderson1998_digitized.csv``). No experiment and no LDVM run
enters.

* :func:`linear_misfit` — the mean relative deviation under one choice of h0/c, reading and basis.
* :func:`reading_evidence` — the two max-AoA readings (first harmonic, true maximum) and the pitch
  amplitude, on both bases, per case.
* :func:`reach_limit` — the largest St at which α0 can be the true maximum angle of attack.

``python -m ldvm_cosim.studies.kinematics`` prints the tables quoted in docs/studies/README.md.
"""

from __future__ import annotations

import math

import numpy as np

from ..motion import anderson
from .linear import anderson_linear
from .reference import CASES, AndersonCase, ReferenceData, load_reference

__all__ = ["linear_misfit", "reading_evidence", "reach_limit", "CANDIDATES"]

CANDIDATES = tuple((r, b) for b in ("trailing_edge", "heave") for r in ("max_aoa", "max_aoa_exact", "pitch_amplitude"))
"""The (reading, strouhal_basis) pairs of :func:`reading_evidence`."""


def _points(case: AndersonCase, ref: ReferenceData):
    """The paper's linear-theory points of a case: (quantity attribute, St, value)."""
    for q, attr in (("CT", "ct"), ("CP", "cp"), ("eta", "eta")):
        x, y = ref.curve(case, q, "linear_theory")
        for st, v in zip(x, y):
            yield attr, float(st), float(v)


def linear_misfit(case: AndersonCase, h0: float | None = None, reading: str = "max_aoa",
                  strouhal_basis: str = "trailing_edge", ref: ReferenceData | None = None,
                  st_max: float | None = None, only=None) -> dict:
    """Mean relative deviation of this project's linear theory from the paper's linear-theory points.

    Parameters
    ----------
    case : AndersonCase
        The case (its data are found by its label).
    h0 : float, optional
        h0/c to compute with (the case's ``h0`` by default).
    reading, strouhal_basis : str, optional
        As for :func:`ldvm_cosim.motion.anderson`.
    ref : ReferenceData, optional
        The digitisation; :func:`load_reference` by default.
    st_max : float, optional
        Only points with St <= ``st_max`` (all if None).
    only : set of (str, float), optional
        Only these (quantity attribute, St) points (to compare choices on the same points).

    Returns
    -------
    dict
        ``mean``: mean over CT, CP and η points of |linear − paper| / |paper| (NaN without points);
        ``n``: the points used; ``unreachable``: the (quantity attribute, St) points where the
        kinematics do not exist (the max-AoA readings above their reach); ``used``: the set of
        (quantity attribute, St) points used.
    """
    ref = ref or load_reference()
    dev, missing = _deviations(case, case.h0 if h0 is None else h0, reading, strouhal_basis, ref, st_max)
    if only is not None:
        dev = {p: v for p, v in dev.items() if p in only}
    return {"mean": float(np.mean(list(dev.values()))) if dev else math.nan, "n": len(dev),
            "unreachable": missing, "used": set(dev)}


def _deviations(case, h0, reading, strouhal_basis, ref, st_max=None):
    """({(quantity attribute, St): |linear − paper| / |paper|}, [points where the kinematics do not exist])."""
    dev, missing = {}, []
    for attr, st, v in _points(case, ref):
        if st_max is not None and st > st_max:
            continue
        try:
            r = anderson_linear(h0, case.alpha0_deg, case.psi_deg, st, reading, strouhal_basis=strouhal_basis)
        except ValueError:  # no θ0 gives α0 as the maximum angle of attack there
            missing.append((attr, st))
            continue
        dev[(attr, st)] = abs(getattr(r, attr) - v) / abs(v)
    return dev, missing


def reading_evidence(cases=CASES, ref: ReferenceData | None = None, candidates=CANDIDATES) -> list[dict]:
    """Per case, the misfit of every (reading, basis) candidate on the points all of them reach.

    Parameters
    ----------
    cases : sequence of AndersonCase, optional
        The cases (the first at h0/c 0.75, as :data:`~ldvm_cosim.studies.reference.CASES` runs it).
    ref : ReferenceData, optional
        The digitisation; :func:`load_reference` by default.
    candidates : sequence of (str, str), optional
        (reading, strouhal_basis) pairs.

    Returns
    -------
    list of dict
        Per case: ``case``, ``n_points`` (all the paper's linear-theory points), ``n_common`` (the
        points every candidate reaches) and ``misfit``: {(reading, basis): mean deviation on the
        common points}; ``reached``: {(reading, basis): points reached}.
    """
    ref = ref or load_reference()
    out = []
    for case in cases:
        full = {c: _deviations(case, case.h0, c[0], c[1], ref)[0] for c in candidates}
        common = set.intersection(*(set(d) for d in full.values()))
        misfit = {c: float(np.mean([d[p] for p in common])) if common else math.nan for c, d in full.items()}
        out.append({"case": case, "n_points": sum(1 for _ in _points(case, ref)), "n_common": len(common),
                    "misfit": misfit, "reached": {c: len(d) for c, d in full.items()}})
    return out


def reach_limit(h0: float, alpha0_deg: float, psi_deg: float, strouhal_basis: str = "trailing_edge",
                reading: str = "max_aoa_exact", st_hi: float = 1.0, tol: float = 1e-4) -> float:
    """The largest St at which :func:`ldvm_cosim.motion.anderson` gives kinematics (by bisection).

    Below it α0 is reachable as the maximum angle of attack of the reading; above it no θ0 gives
    it (the smallest maximum grows with the frequency, so the reachable St form one interval from 0).

    Parameters
    ----------
    h0, alpha0_deg, psi_deg : float
        The case: h0/c, α0 [deg], ψ [deg].
    strouhal_basis, reading : str, optional
        As for :func:`ldvm_cosim.motion.anderson`.
    st_hi : float, optional
        The upper end of the search (returned if every St up to it is reachable).
    tol : float, optional
        The bisection's tolerance in St.

    Returns
    -------
    float
        The reach limit in St (within ``tol``, from below).
    """
    def ok(st):
        """Whether the kinematics exist at ``st``."""
        try:
            anderson(h0, math.radians(alpha0_deg), math.radians(psi_deg), st, reading=reading,
                     strouhal_basis=strouhal_basis)
            return True
        except ValueError:
            return False

    if ok(st_hi):
        return st_hi
    lo, hi = 1e-3, st_hi
    while hi - lo > tol:
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if ok(mid) else (lo, mid)
    return lo


def _main() -> None:
    """Print the evidence tables of docs/studies/README.md (section 2)."""
    ref = load_reference()
    print("Misfit of this project's linear theory to the paper's linear-theory points (mean |rel. dev.|, "
          "CT, CP and eta, on the points every candidate reaches):")
    print("case | points (common) | " + " | ".join(f"{r} / {b}" for r, b in CANDIDATES))
    for row in reading_evidence(ref=ref):
        cells = " | ".join(f"{row['misfit'][c]:.3f} ({row['reached'][c]})" for c in CANDIDATES)
        print(f"{row['case'].title} | {row['n_points']} ({row['n_common']}) | {cells}")
    pair = (("max_aoa", "trailing_edge"), ("max_aoa_exact", "trailing_edge"), ("max_aoa", "heave"))
    print("\nThe same on the points that these three reach (the test's comparison):")
    print("case | points (common) | " + " | ".join(f"{r} / {b}" for r, b in pair))
    for row in reading_evidence(ref=ref, candidates=pair):
        cells = " | ".join(f"{row['misfit'][c]:.3f}" for c in pair)
        print(f"{row['case'].title} | {row['n_points']} ({row['n_common']}) | {cells}")
    print("\nFirst case (labelled h0/c 0.25) under both labels, first-harmonic reading:")
    case1 = CASES[0]
    for b in ("trailing_edge", "heave"):
        for st_max in (None, 0.21):
            m = {h: linear_misfit(case1, h0=h, strouhal_basis=b, ref=ref, st_max=st_max) for h in (0.25, 0.75)}
            print(f"basis {b}, St <= {st_max or 'all'}: h0/c 0.25: {m[0.25]['mean']:.3f} ({m[0.25]['n']} pts), "
                  f"0.75: {m[0.75]['mean']:.3f} ({m[0.75]['n']} pts)")
    print("\nLargest St at which alpha0 = 15 deg is the true maximum angle of attack (max_aoa_exact), "
          "and the first-harmonic reading's limit:")
    for h0, psi in ((0.25, 90.0), (0.75, 90.0), (0.75, 75.0)):
        for b in ("trailing_edge", "heave"):
            ex = reach_limit(h0, 15.0, psi, b)
            hm = reach_limit(h0, 15.0, psi, b, reading="max_aoa")
            print(f"h0/c {h0}, psi {psi:g}, basis {b}: exact St <= {ex:.3f}; first harmonic St <= {hm:.3f}")


if __name__ == "__main__":
    _main()
