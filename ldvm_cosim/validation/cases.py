"""The validation cases, shared by the test suite and the validation report.

Each function runs the real solver (through :func:`ldvm_cosim.simulate.simulate`) and returns what
the theory is compared with.

Notes
-----
Error measure of the harmonic cases: the complex error |C − C_ref| relative to
max(|C_ref|, floor), floor = |Cl_ref| for Cl, 0.25|Cl_ref| for Cm and 0.05|Cl_ref| for Ch
(:func:`harmonic_errors`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..analysis import cycle_analysis, first_harmonic
from ..aero.config import SolverConfig
from ..motion import Constant, Harmonic
from ..simulate import History, simulate
from ..theory.garrick import garrick_plunge
from ..theory.theodorsen import harmonic_loads
from ..theory.wagner import wagner

__all__ = ["HarmonicResult", "harmonic_case", "harmonic_errors", "wagner_case", "garrick_case",
           "MERCHANT_CASES", "WAGNER_S"]

WAGNER_S = (1.0, 2.0, 5.0, 10.0, 20.0)

# The five Theodorsen cases of the 2016 flap study (Merchant): (alpha0 [deg], h0/c, beta0 [deg]),
# all at k = 3.93 with zero phases, pivot 0.2c, hinge 0.5c where there is a flap.
MERCHANT_CASES = {
    "A": dict(alpha0=7.5, h0=0.0, beta0=0.0, hinge=None),
    "B": dict(alpha0=0.0, h0=0.1, beta0=0.0, hinge=None),
    "C": dict(alpha0=10.0, h0=0.1, beta0=0.0, hinge=None),
    "D": dict(alpha0=0.0, h0=0.0, beta0=2.5, hinge=0.5),
    "E": dict(alpha0=7.5, h0=0.1, beta0=5.0, hinge=0.5),
}


@dataclass
class HarmonicResult:
    """A harmonic case: the first harmonics of the solver's loads next to Theodorsen's.

    Attributes
    ----------
    k : float
        Reduced frequency k = ωc/(2U).
    cl : complex
        First harmonic of the solver's Cl (Cl(t) ≈ mean + Re[cl e^{iωt}]).
    cm, ch : complex
        Those of Cm and Ch, alike.
    ref : HarmonicLoads
        Theodorsen's (:class:`ldvm_cosim.theory.theodorsen.HarmonicLoads`).
    history : History
        The run.
    omega : float
        ω [rad/time unit].
    """

    k: float
    cl: complex           # first harmonic of the solver's Cl (Cl(t) ≈ mean + Re[cl e^{iωt}])
    cm: complex
    ch: complex
    ref: object           # theory.theodorsen.HarmonicLoads
    history: History
    omega: float

    @property
    def errors(self) -> dict:
        """The relative errors against theory, :func:`harmonic_errors`."""
        return harmonic_errors(self.cl, self.cm, self.ch, self.ref)


def harmonic_errors(cl, cm, ch, ref) -> dict:
    """The relative first-harmonic errors of Cl, Cm (and Ch) against Theodorsen's.

    Parameters
    ----------
    cl, cm, ch : complex
        The solver's first harmonics.
    ref : HarmonicLoads
        Theodorsen's.

    Returns
    -------
    dict
        ``{"cl", "cm"(, "ch")}``: |C − C_ref| / max(|C_ref|, floor), floors |Cl_ref|, 0.25|Cl_ref| and
        0.05|Cl_ref| (module docstring); ``ch`` only with a flap.
    """
    base = abs(ref.cl)
    out = {"cl": abs(cl - ref.cl) / max(base, 1e-300),
           "cm": abs(cm - ref.cm) / max(abs(ref.cm), 0.25 * base)}
    if ref.ch is not None:
        out["ch"] = abs(ch - ref.ch) / max(abs(ref.ch), 0.05 * base)
    return out


def harmonic_case(k: float, alpha0: float = 0.0, h0: float = 0.0, beta0: float = 0.0,
                  phase_alpha: float = 0.0, phase_h: float = 0.0, phase_beta: float = 0.0,
                  pivot: float = 0.25, hinge: float | None = None, cycles: int = 4,
                  config: SolverConfig | None = None, **config_kw) -> HarmonicResult:
    """Run α = Re[α0 e^{i(ωt+φα)}], h, β alike from rest and take the first harmonic of the last whole cycle.

    Parameters
    ----------
    k : float
        Reduced frequency k = ωc/(2U).
    alpha0, beta0 : float, optional
        Pitch and flap amplitudes [rad].
    h0 : float, optional
        Heave amplitude [chords].
    phase_alpha, phase_h, phase_beta : float, optional
        Phases φ [rad].
    pivot : float, optional
        Pivot, chord fraction.
    hinge : float, optional
        Hinge, chord fraction; None: no flap.
    cycles : int, optional
        The number of cycles run.
    config : SolverConfig, optional
        Replaces ``pivot``, ``hinge`` and ``config_kw``.
    **config_kw
        Go to :class:`SolverConfig` (dt, n_nodes, scheme, ...).

    Returns
    -------
    HarmonicResult
        The solver's first harmonics and Theodorsen's.
    """
    cfg = config or SolverConfig(pivot=pivot, hinge=hinge, **config_kw)
    motion = Harmonic.from_k(k, cfg.chord, cfg.u_ref, alpha_amp=alpha0, alpha_phase=phase_alpha,
                             h_amp=h0 * cfg.chord, h_phase=phase_h, beta_amp=beta0, beta_phase=phase_beta)
    hist = simulate(cfg, motion, duration=cycles * motion.period)
    t = hist["t"]
    cl, _ = first_harmonic(t, hist["cl"], motion.omega)
    cm, _ = first_harmonic(t, hist["cm"], motion.omega)
    ch, _ = first_harmonic(t, hist["ch"], motion.omega)
    ref = harmonic_loads(k, alpha0=alpha0, h0=h0, beta0=beta0, phase_alpha=phase_alpha, phase_h=phase_h,
                         phase_beta=phase_beta, pivot=cfg.pivot, hinge=cfg.hinge)
    return HarmonicResult(k, cl, cm, ch, ref, hist, motion.omega)


def wagner_case(alpha: float = math.radians(1.0), s_max: float = 20.0, **config_kw):
    """Impulsive start at constant α.

    Parameters
    ----------
    alpha : float, optional
        α [rad].
    s_max : float, optional
        The run length in s = 2Ut/c.
    **config_kw
        Go to :class:`SolverConfig`.

    Returns
    -------
    tuple of ndarray
        (s, Cl/(2πα), exact φ(s)) with s = 2Ut/c.
    """
    cfg = SolverConfig(**config_kw)
    hist = simulate(cfg, Constant(alpha=alpha), duration=s_max * cfg.chord / (2 * cfg.u_ref) * 1.001)
    s = 2.0 * cfg.u_ref * hist["t"] / cfg.chord
    ratio = hist["cl"] / (2.0 * math.pi * alpha)
    return s, ratio, wagner(s)


def wagner_at(s, ratio, s_points=WAGNER_S) -> np.ndarray:
    """The solver's Cl/(2πα) at the given s (linear interpolation between steps).

    Parameters
    ----------
    s, ratio : ndarray
        s = 2Ut/c and Cl/(2πα), from :func:`wagner_case`.
    s_points : sequence of float, optional
        The s to evaluate at.

    Returns
    -------
    ndarray
        Cl/(2πα) at ``s_points``.
    """
    return np.interp(np.asarray(s_points, dtype=float), s, ratio)


def garrick_case(k: float, h0: float = 0.01, cycles: int = 4, **config_kw) -> dict:
    """Pure plunge h = Re[h0 e^{iωt}]: cycle-averaged CT, CP, η over the last cycle, next to Garrick's.

    Garrick (1936): CT = 4πk²h0²(F²+G²), CP = 4πk²h0²F, η = (F²+G²)/F.

    Parameters
    ----------
    k : float
        Reduced frequency k = ωc/(2U).
    h0 : float, optional
        Heave amplitude [chords].
    cycles : int, optional
        The number of cycles run; the last is analysed.
    **config_kw
        Go to :class:`SolverConfig`.

    Returns
    -------
    dict
        ``ct``, ``cp``, ``eta``, ``ct_ref``, ``cp_ref``, ``eta_ref`` and the ``history``.

    References
    ----------
    I. E. Garrick, "Propulsion of a flapping and oscillating airfoil", NACA Report 567 (1936).
    """
    cfg = SolverConfig(**config_kw)
    motion = Harmonic.from_k(k, cfg.chord, cfg.u_ref, h_amp=h0 * cfg.chord)
    hist = simulate(cfg, motion, n_steps=math.ceil(cycles * motion.period / cfg.dt - 1e-9))
    res = cycle_analysis(hist, motion.period, cycles=(cycles, cycles), chord=cfg.chord, u_ref=cfg.u_ref)
    g = garrick_plunge(k, h0)
    return {"ct": res.ct, "cp": res.cp, "eta": res.eta, "ct_ref": g.ct, "cp_ref": g.cp, "eta_ref": g.eta,
            "history": hist}
