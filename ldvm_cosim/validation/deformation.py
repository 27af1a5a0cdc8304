"""Camber modes and the flap against the linear thin-aerofoil theory of a harmonic deformation.

The reference is :mod:`ldvm_cosim.theory.thin_aerofoil` (the Küssner–Schwarz pressure jump of any
harmonic motion of the camber line z = h − α(x − x_p) − β(x − x_b)H(x − x_b) + c Σ q_j φ_j). The
LDVM runs the same motion Re[x e^{iωt}] (complex amplitudes x; h [c], α and β [rad], q_j
dimensionless) from rest with small amplitudes, LEVs off, N = 70, dt = 0.015 c/U, pivot 0.25c,
4 cycles; it is read over the last cycle:

- :func:`mode_errors`: a camber mode alone (q_0 = 0.005): the first harmonics of Cl, Cm (about the
  pivot) and the generalised force C_Q = ∫ΔC_p φ d(x/c), as errors |Y − Y_ref| / |Y_ref| of the
  complex amplitudes;
- :func:`propulsion_case`: heave h_0 = 0.02c with a flap (hinge 0.75c, 2°, at a phase to the heave)
  or a camber mode (q_0 = 0.01, 90° ahead of the heave): the mean thrust CT = −mean Cd (suction and
  the chordwise pressure force on the flap and the deformed camber line) and input power CP
  (:func:`ldvm_cosim.analysis.cycle_analysis`), as relative errors of the means;
- :func:`uniform_mode_as_heave`, :func:`flap_mode_as_flap`, :func:`table_as_callable`: the LDVM
  against itself, a mode against the rigid motion or the mode shape it stands for.

Signs: h up, α nose-up, β trailing-edge down, φ up (docs/formulation.md); the coefficients are
per ½ρU²c (CP per ½ρU³c). ``examples/deformation_linear_check.py`` prints the tables of
docs/validation/deformation_theory.md through :func:`modes_table` and :func:`propulsion_table`; the
validation report's section is ``ldvm_cosim.validation.report.deformation_section``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

__all__ = ["DT", "CYCLES", "MODES", "PROPULSION", "K_MODES", "K_PROPULSION", "CL_TARGET", "CM_TARGET",
           "Q_FORCE_TARGET", "MEAN_TARGET", "EQUIVALENCE_CL_TARGET", "FLAP_Q_FORCE_TARGET", "TABLE_TARGET",
           "harmonic_run", "harmonic", "last_cycle_means", "theory_mode", "relative_error", "ModeErrors",
           "mode_errors", "PropulsionCase", "propulsion_case", "Equivalence", "uniform_mode_as_heave",
           "flap_mode_as_flap", "table_as_callable", "equivalences", "modes_table", "propulsion_table"]

#: The time step [c/U] and the cycles run from rest.
DT = 0.015
CYCLES = 4

#: The camber modes compared (``SolverConfig.modes`` specs), by their name in the tables.
MODES = {"parabolic x^2": {"kind": "polynomial", "n": 2},
         "free-free beam 1": {"kind": "beam", "n": 1, "support": "free_free"},
         "cantilever (clamped LE) 1": {"kind": "beam", "n": 1, "support": "clamped_le"}}

#: The thrust and power cases: name → ("flap", phase of the flap ahead of the heave [deg]) or
#: ("mode", a key of :data:`MODES`).
PROPULSION = {"flap 0": ("flap", 0.0), "flap 90": ("flap", 90.0), "flap 180": ("flap", 180.0),
              "mode + parabolic x^2": ("mode", "parabolic x^2"),
              "mode + free-free beam 1": ("mode", "free-free beam 1")}

#: The reduced frequencies k = ωc/2U of the two grids.
K_MODES = (0.5, 1.0, 2.0)
K_PROPULSION = (0.5, 1.0)

#: Targets (fractions): a mode's Cl, Cm and C_Q against the theory; CT and CP against the theory.
CL_TARGET, CM_TARGET, Q_FORCE_TARGET = 0.015, 0.035, 0.035
MEAN_TARGET = 0.02
#: Targets of the equivalences: Cl of a mode against the rigid motion; C_Q of the flap-shaped mode
#: against Ch; Cl and C_Q of a tabulated shape against the callable.
EQUIVALENCE_CL_TARGET, FLAP_Q_FORCE_TARGET, TABLE_TARGET = 0.005, 0.02, 0.002

#: The flap's hinge [c] in the flap cases and the flap-shaped mode.
HINGE = 0.75


# ------------------------------------------------------------------------------------------ runs
def harmonic_run(k: float, h: complex = 0.0, alpha: complex = 0.0, beta: complex = 0.0, q=(), specs=(),
                 pivot: float = 0.25, hinge: float | None = None, cycles: int = CYCLES, dt: float = DT):
    """The LDVM run of the harmonic motion Re[x e^{iωt}] from rest (LEVs off, c = U = 1).

    Parameters
    ----------
    k : float
        The reduced frequency ωc/2U.
    h, alpha, beta : complex, optional
        Complex amplitudes of the heave [c, up], the pitch about ``pivot`` [rad, nose-up] and the
        flap about ``hinge`` [rad, trailing edge down].
    q : sequence of complex, optional
        Complex amplitudes of the modal coordinates (dimensionless), one per shape of ``specs``.
    specs : sequence, optional
        The mode shapes (anything ``SolverConfig.modes`` takes).
    pivot, hinge : float, optional
        Chord fractions; ``hinge=None``: no flap.
    cycles : int, optional
        Periods run.
    dt : float, optional
        The step [c/U].

    Returns
    -------
    hist : dict of ndarray
        Per step: ``t``, ``cl``, ``cd``, ``cm``, ``ch``, ``cn``, ``cs``, the rates ``h_dot``,
        ``alpha_dot``, ``beta_dot`` and per mode ``q_dot_j``, ``q_force_j`` (j = 1, 2, …), as
        :func:`ldvm_cosim.analysis.cycle_analysis` reads them.
    period : float
        2π/ω [c/U].
    """
    from ..aero.config import SolverConfig
    from ..aero.solver import AeroSolver
    from ..aero.state import BodyState

    omega = 2.0 * k
    q = np.asarray(q, dtype=complex)

    def state(t):
        e = np.exp(1j * omega * t)
        d = 1j * omega * e
        return BodyState(h=(h * e).real, h_dot=(h * d).real, alpha=(alpha * e).real, alpha_dot=(alpha * d).real,
                         beta=(beta * e).real, beta_dot=(beta * d).real, q=tuple((q * e).real),
                         q_dot=tuple((q * d).real))

    solver = AeroSolver(SolverConfig(pivot=pivot, hinge=hinge, modes=tuple(specs)))
    solver.reset(state(0.0))
    period = 2.0 * math.pi / omega
    loads_keys = ("cl", "cd", "cm", "ch", "cn", "cs")
    rows = {key: [] for key in ("t", *loads_keys, "h_dot", "alpha_dot", "beta_dot")}
    for j in range(1, len(q) + 1):
        rows[f"q_dot_{j}"], rows[f"q_force_{j}"] = [], []
    for i in range(1, math.ceil(cycles * period / dt - 1e-9) + 1):
        body = state(i * dt)
        loads = solver.step(body, dt)
        rows["t"].append(loads.time)
        for key in loads_keys:
            rows[key].append(getattr(loads, key))
        for key in ("h_dot", "alpha_dot", "beta_dot"):
            rows[key].append(getattr(body, key))
        for j in range(len(q)):
            rows[f"q_dot_{j + 1}"].append(body.q_dot[j])
            rows[f"q_force_{j + 1}"].append(loads.q_force[j])
    return {key: np.array(v) for key, v in rows.items()}, period


def harmonic(hist, key: str, k: float) -> complex:
    """The first harmonic Y of ``hist[key]`` over the last period, y ≈ mean + Re[Y e^{iωt}], ω = 2k."""
    from ..analysis import first_harmonic

    return first_harmonic(hist["t"], hist[key], 2.0 * k)[0]


def _last_cycle(hist, period: float, dt: float) -> int:
    """The number (1-based) of the last whole cycle of ``hist``."""
    return int(math.floor((hist["t"][-1] + 0.5 * dt) / period))


def last_cycle_means(hist, period: float, dt: float = DT) -> tuple[float, float]:
    """(CT, CP) of the last whole cycle by :func:`ldvm_cosim.analysis.cycle_analysis`.

    CT = −mean Cd per ½ρU²c; CP = −mean(Cl ḣ + Cm α̇ + Ch β̇ + Σ C_Qj q̇_j) per ½ρU³c.
    """
    from ..analysis import cycle_analysis

    n = _last_cycle(hist, period, dt)
    ca = cycle_analysis(hist, period, cycles=(n, n))
    return ca.ct, ca.cp


def _last_cycle_thrust_parts(hist, period: float, dt: float = DT) -> tuple[float, float]:
    """(mean Cs, mean Cx_p = −Cd − Cs) of the last whole cycle, the samples of cycle_analysis's
    window: the suction and the chordwise pressure thrust (α = 0, so −Cd is the chordwise force)."""
    n = _last_cycle(hist, period, dt)
    t = hist["t"]
    last = (t > (n - 1 + 1e-9) * period) & (t <= (n + 1e-9) * period)   # cycle_analysis's window
    cs = float(np.mean(hist["cs"][last]))
    return cs, float(np.mean(-hist["cd"][last])) - cs


def theory_mode(spec, q0: complex, pivot: float = 0.25):
    """The :class:`ldvm_cosim.theory.thin_aerofoil.Mode` of the shape ``spec`` with amplitude ``q0``."""
    from ..aero.modes import from_spec
    from ..theory.thin_aerofoil import Mode

    shape = from_spec(spec)
    return Mode(lambda x: shape.values(x, pivot), lambda x: shape.slopes(x, pivot), q0)


def relative_error(got, want) -> float:
    """|got − want| / |want| (complex amplitudes or means)."""
    return abs(got - want) / abs(want)


# ------------------------------------------------------------------------------------------ modes
@dataclass(frozen=True)
class ModeErrors:
    """A mode alone against the theory: relative errors (fractions) of the first harmonics of Cl,
    Cm (about the pivot 0.25c) and C_Q, and the complex amplitudes of C_Q (LDVM, theory)."""

    mode: str
    k: float
    cl: float
    cm: float
    q_force: float
    q_force_ldvm: complex
    q_force_theory: complex

    def met(self) -> bool:
        """Each error within its target (:data:`CL_TARGET`, :data:`CM_TARGET`, :data:`Q_FORCE_TARGET`)."""
        return self.cl <= CL_TARGET and self.cm <= CM_TARGET and self.q_force <= Q_FORCE_TARGET


def mode_errors(name: str, k: float, q0: float = 0.005, cycles: int = CYCLES) -> ModeErrors:
    """The mode ``name`` (a key of :data:`MODES`) alone at amplitude ``q0``: LDVM against the theory.

    Parameters
    ----------
    name : str
        The mode.
    k : float
        The reduced frequency ωc/2U.
    q0 : float, optional
        The modal amplitude (dimensionless; the camber line's displacement is c q0 φ).
    cycles : int, optional
        Periods run from rest; the last is read.

    Returns
    -------
    ModeErrors
    """
    from ..theory.thin_aerofoil import HarmonicMotion, thin_aerofoil_loads

    spec = MODES[name]
    hist, _ = harmonic_run(k, q=[q0], specs=[spec], cycles=cycles)
    th = thin_aerofoil_loads(HarmonicMotion(k, modes=(theory_mode(spec, q0),)))
    qf = harmonic(hist, "q_force_1", k)
    return ModeErrors(name, k, relative_error(harmonic(hist, "cl", k), th.cl),
                      relative_error(harmonic(hist, "cm", k), th.cm), relative_error(qf, th.q_force[0]),
                      qf, complex(th.q_force[0]))


# ------------------------------------------------------------------------------------------ thrust and power
@dataclass(frozen=True)
class PropulsionCase:
    """Mean thrust and power of the last cycle, LDVM and theory (per ½ρU²c and ½ρU³c).

    ``cs``/``cx_pressure`` split the LDVM's CT into its mean suction and its mean chordwise pressure
    thrust; ``cs_theory``/``ct_pressure_theory`` the theory's the same way."""

    case: str
    k: float
    ct: float
    ct_theory: float
    cp: float
    cp_theory: float
    cs: float
    cx_pressure: float
    cs_theory: float
    ct_pressure_theory: float

    @property
    def ct_error(self) -> float:
        return relative_error(self.ct, self.ct_theory)

    @property
    def cp_error(self) -> float:
        return relative_error(self.cp, self.cp_theory)

    def met(self) -> bool:
        """CT and CP within :data:`MEAN_TARGET`."""
        return self.ct_error <= MEAN_TARGET and self.cp_error <= MEAN_TARGET


def propulsion_case(case: str, k: float, h0: float = 0.02, beta0: float = math.radians(2.0), q0: float = 0.01,
                    cycles: int = CYCLES) -> PropulsionCase:
    """Heave with a flap or a camber mode (``case`` a key of :data:`PROPULSION`): CT and CP, LDVM and theory.

    Parameters
    ----------
    case : str
        ``"flap <phase>"``: the flap (hinge 0.75c) at amplitude ``beta0``, its phase ahead of the
        heave; ``"mode + <mode>"``: the mode at amplitude ``q0``, 90° ahead of the heave.
    k : float
        The reduced frequency ωc/2U.
    h0 : float, optional
        The heave amplitude [c].
    beta0 : float, optional
        The flap amplitude [rad].
    q0 : float, optional
        The modal amplitude (dimensionless).
    cycles : int, optional
        Periods run from rest; the last is read.

    Returns
    -------
    PropulsionCase
    """
    from ..theory.thin_aerofoil import HarmonicMotion, thin_aerofoil_loads

    kind, what = PROPULSION[case]
    if kind == "flap":
        beta = beta0 * np.exp(1j * math.radians(what))
        hist, period = harmonic_run(k, h=h0, beta=beta, hinge=HINGE, cycles=cycles)
        th = thin_aerofoil_loads(HarmonicMotion(k, h=h0, beta=beta, hinge=HINGE))
    else:
        spec, qa = MODES[what], q0 * 1j
        hist, period = harmonic_run(k, h=h0, q=[qa], specs=[spec], cycles=cycles)
        th = thin_aerofoil_loads(HarmonicMotion(k, h=h0, modes=(theory_mode(spec, qa),)))
    ct, cp = last_cycle_means(hist, period)
    cs, cxp = _last_cycle_thrust_parts(hist, period)
    return PropulsionCase(case, k, ct, th.ct, cp, th.cp, cs, cxp, th.cs_mean, th.ct_pressure)


# ------------------------------------------------------------------------------------------ equivalences
@dataclass(frozen=True)
class Equivalence:
    """One LDVM run against another that should give the same load: the relative error (a fraction)
    and its target."""

    name: str
    quantity: str
    error: float
    target: float

    def met(self) -> bool:
        return self.error <= self.target


def uniform_mode_as_heave(k: float = 1.0, h0: float = 0.01, cycles: int = 3) -> list[Equivalence]:
    """φ = 1 with q = h/c against the heave h (up): the first harmonic of Cl, and C_Q = ∫ΔC_p d(x/c)
    against the normal-force coefficient Cn (the largest difference over the run relative to the
    largest |Cn|, which is round-off)."""
    hist, _ = harmonic_run(k, q=[h0], specs=[{"kind": "polynomial", "n": 0}], cycles=cycles)
    ref, _ = harmonic_run(k, h=h0, cycles=cycles)
    cn_error = float(np.max(np.abs(hist["q_force_1"] - ref["cn"])) / np.max(np.abs(ref["cn"])))
    return [Equivalence("uniform mode = heave", "Cl", relative_error(harmonic(hist, "cl", k), harmonic(ref, "cl", k)),
                        EQUIVALENCE_CL_TARGET),
            Equivalence("uniform mode = heave", "C_Q against Cn (every step)", cn_error, 1e-6)]


def _flap_shape(x):
    """φ = min(0, x_b/c − x/c): the flap's camber line per radian."""
    return np.minimum(0.0, HINGE - np.asarray(x, dtype=float))


def _flap_slope(x):
    return np.where(np.asarray(x, dtype=float) > HINGE, -1.0, 0.0)


def flap_mode_as_flap(k: float = 1.0, beta0: float = math.radians(1.0), cycles: int = CYCLES) -> list[Equivalence]:
    """φ = min(0, x_b/c − x/c) with q = β against the flap β (hinge 0.75c): the first harmonics of Cl,
    and of C_Q against the hinge moment Ch."""
    from ..aero.modes import Callable

    mode = Callable(_flap_shape, _flap_slope, name="flap_mode", breaks=(HINGE,))
    hist, _ = harmonic_run(k, q=[beta0], specs=[mode], cycles=cycles)
    ref, _ = harmonic_run(k, beta=beta0, hinge=HINGE, cycles=cycles)
    return [Equivalence("flap-shaped mode = flap", "Cl", relative_error(harmonic(hist, "cl", k), harmonic(ref, "cl", k)),
                        EQUIVALENCE_CL_TARGET),
            Equivalence("flap-shaped mode = flap", "C_Q against Ch",
                        relative_error(harmonic(hist, "q_force_1", k), harmonic(ref, "ch", k)), FLAP_Q_FORCE_TARGET)]


def table_as_callable(k: float = 1.0, q0: float = 0.01, cycles: int = 3, points: int = 41) -> list[Equivalence]:
    """φ = (x/c)² as a spline table of ``points`` points against the callable (finite-difference
    slopes): the first harmonics of Cl and C_Q."""
    x = np.linspace(0.0, 1.0, points)
    table, _ = harmonic_run(k, q=[q0], specs=[(x, x ** 2)], cycles=cycles)
    func, _ = harmonic_run(k, q=[q0], specs=[lambda xc: xc ** 2], cycles=cycles)
    name = f"x² table ({points} points) = callable"
    return [Equivalence(name, key, relative_error(harmonic(table, col, k), harmonic(func, col, k)), TABLE_TARGET)
            for key, col in (("Cl", "cl"), ("C_Q", "q_force_1"))]


def equivalences(k: float = 1.0) -> list[Equivalence]:
    """The three equivalences at ``k``: :func:`uniform_mode_as_heave`, :func:`flap_mode_as_flap`,
    :func:`table_as_callable`."""
    return uniform_mode_as_heave(k) + flap_mode_as_flap(k) + table_as_callable(k)


# ------------------------------------------------------------------------------------------ tables
def modes_table(rows) -> list[str]:
    """The markdown table of :class:`ModeErrors` rows: errors in %."""
    return ["| mode | k | Cl | Cm (pivot 0.25c) | C_Q |", "|---|---|---|---|---|",
            *(f"| {r.mode} | {r.k:g} | {100 * r.cl:.2f} | {100 * r.cm:.2f} | {100 * r.q_force:.2f} |" for r in rows)]


def propulsion_table(rows) -> list[str]:
    """The markdown table of :class:`PropulsionCase` rows: CT and CP, LDVM and theory, errors in %,
    and the theory's CT split into its mean suction and its mean pressure thrust."""
    return ["| case | k | CT LDVM | CT theory | error % | CP LDVM | CP theory | error % | theory: suction, pressure |",
            "|---|---|---|---|---|---|---|---|---|",
            *(f"| {r.case} | {r.k:g} | {r.ct:.6f} | {r.ct_theory:.6f} | {100 * r.ct_error:.2f} | {r.cp:.6f} | "
              f"{r.cp_theory:.6f} | {100 * r.cp_error:.2f} | {r.cs_theory:.6f}, {r.ct_pressure_theory:.6f} |"
              for r in rows)]
