"""A chordwise-flexible plate: an Euler–Bernoulli strip in modal form, with its own step call.

The plate is the aerofoil's camber line, deformed by η_def(x, t) = c Σ_j q_j(t) φ_j(x/c) (positive
up) in the **same** mode shapes φ_j as the aerofoil's ``SolverConfig.modes``
(:mod:`ldvm_cosim.aero.modes`), per unit span, carried by a rigid motion (heave h of the pivot,
positive up; pitch α nose-up; flap β trailing-edge down) that is either prescribed (a
:mod:`ldvm_cosim.motion` callable) or given from outside (:class:`SectionWithPlate`, the FMU).

**Parameters and units** (SI if the inputs are; the aerofoil's c, U, ρ):

    m(x)    mass per unit chord and span [kg/m²] (uniform, or a table over x/c, linear between points);
            :func:`plate_mass_from_ratio` gives the uniform m of a mass ratio μ = m c/(πρb²), b = c/2
    EI(x)   bending stiffness per unit span [N·m²/m = N·m] (uniform, or a table over x/c)
    ζ_j     modal damping ratios (one per mode, or one for all)

**Equations.** With ξ = x/c and the dimensionless q_j (the aerofoil's), Lagrange's equations of the
strip with kinetic energy ½∫ m (ẇ_rigid + η̇_def)² dx and strain energy ½∫ EI (∂²η_def/∂x²)² dx are

    M q̈ + C q̇ + K q = Q_aero + Q_inertial,

    M_jk = c³ ∫₀¹ m φ_j φ_k dξ,      K_jk = (1/c) ∫₀¹ EI φ_j'' φ_k'' dξ   (φ'' = d²φ/dξ²),
    C_jj = 2 ζ_j √(K_jj M_jj)  (diagonal: the damping of each uncoupled mode, the typical section's definition),
    Q_aero,j = ½ρU²c · c · C_Qj     (C_Qj = ``Loads.q_force``, ∫₀¹ ΔC_p φ_j dξ, ΔC_p positive pushing up),
    Q_inertial,j = −(S_h,j ḧ + S_α,j α̈ + S_β,j β̈),
    S_h,j = c² ∫₀¹ m φ_j dξ,   S_α,j = −c³ ∫₀¹ m (ξ − ξ_p) φ_j dξ,   S_β,j = −c³ ∫_{ξ_b}^1 m (ξ − ξ_b) φ_j dξ.

M is in [kg·m²/m], C in [kg·m²/(s·m)], K and Q in [N·m/m] (work per unit q_j, per span; q_j is
dimensionless). The aerodynamic force is the one conjugate to q_j (virtual work ∫ Δp δη dx with
δη = c φ_j δq_j), exactly as the hinge moment ½ρU²c·c·Ch enters the section's flap equation: the flap
mode φ = min(0, ξ_b − ξ) gives Ch. Q_inertial is the d'Alembert force of the rigid motion's
acceleration (small angles: a point at ξ moves up by h − α c(ξ − ξ_p) − β c(ξ − ξ_b)₊); it vanishes
for the free–free modes of a uniform plate (orthogonal to the rigid modes) but not for modes clamped at
the leading edge. The reaction of the modes on the rigid motion is not modelled here: with a prescribed
motion it is whatever the prescription needs; in :class:`SectionWithPlate` it is neglected (one-way
base excitation, exact when S_h = S_α = S_β = 0). Centrifugal (α̇²) and large-angle terms are left out.

**Quadrature and curvatures.** Gauss–Legendre with ``n_quad`` points on each piece of [0, 1] between
breaks (the pivot for ``clamped_pivot`` modes, the hinge, the nodes of the m and EI tables). φ'' is
closed-form for the built-in shapes (beam, polynomial, Chebyshev); the second derivative of the cubic
spline for a table (piecewise linear: K of a tabulated shape is only as good as its table); and for a
callable a central difference of its slopes with step :data:`CURVATURE_STEP` (error O(step²) plus
round-off ~1e-16/step² of φ). For the uniform strip with beam modes, K and M come out diagonal with
K_nn/M_nn = (β_n L)⁴ EI/(m L⁴), L = c (tested).

**Time integration.** Newmark's method, average acceleration by default (γ = ½, β = ¼, as the typical
section): linear, one solve per step. ``step(loads, dt)`` takes the loads at the **end** of the step
and returns the :class:`~ldvm_cosim.BodyState` at t + dt (the rigid part from the motion, q and q̇
from the plate). ``set_loads`` replaces the force acting now; ``get_state`` / ``set_state`` restore
everything bitwise (the energy accounts included).

**Energy.** ``energy()`` = ½ q̇ᵀM q̇ + ½ qᵀK q (relative motion); over each step the plate accumulates
the works of Q_aero and Q_inertial and the damping dissipation, each as ½(f_n + f_{n+1})·(q_{n+1} − q_n).
With average acceleration the discrete balance W_aero + W_inertial = ΔE + D is then exact (to
round-off) for the forces the integrator used; ``set_loads`` re-books the last step's aerodynamic work
with the replaced force, so that in a coupled run the residual of :meth:`energy_balance` measures the
energy the coupling itself creates or destroys (zero to the tolerance with the implicit master).
"""

from __future__ import annotations

import dataclasses
import json
import math

import numpy as np

from ..aero.modes import Builtin, ModeShape, Table, _pivot_mode, beam_eigenvalue, from_spec
from ..aero.state import BodyState
from ..aero.statefile import pack, unpack
from .newmark_state import NewmarkState

__all__ = ["FlexiblePlate", "SectionWithPlate", "mode_curvature", "plate_mass_from_ratio", "CURVATURE_STEP",
           "RIGID_FIELDS"]

_KIND = "flexible_plate"
#: Step (in x/c) of the central difference of the slopes that gives φ'' of a callable shape.
CURVATURE_STEP = 1e-4
#: The rigid kinematics the plate carries: values, rates and accelerations of h, α, β.
RIGID_FIELDS = ("h", "alpha", "beta", "h_dot", "alpha_dot", "beta_dot", "h_ddot", "alpha_ddot", "beta_ddot")
#: Time step of the central difference that gives the acceleration of a motion without an exact one.
MOTION_FD_STEP = 1e-5


def plate_mass_from_ratio(mu: float, chord: float = 1.0, rho: float = 1.0) -> float:
    """The uniform mass per unit chord and span m [kg/m²] of a plate of mass ratio μ = m c/(πρb²).

    Parameters
    ----------
    mu : float
        μ = (mass per span)/(πρb²), b = c/2 (the typical section's mass ratio), finite and > 0.
    chord, rho : float, optional
        c [m] and ρ [kg/m³].

    Returns
    -------
    float
        m = μπρb²/c.

    Raises
    ------
    ValueError
        If ``mu`` is not finite and > 0.
    """
    if not (isinstance(mu, (int, float)) and math.isfinite(mu) and mu > 0):
        raise ValueError(f"plate_mass_from_ratio: mu = {mu!r}: must be finite and > 0")
    b = 0.5 * chord
    return mu * math.pi * rho * b * b / chord


# ------------------------------------------------------------------------------------- curvatures
def _beam_curvature(shape: Builtin, xc, pivot):
    """d²φ/dξ² of a built-in beam mode, closed form (the derivative of modes.py's slopes)."""
    scale = shape._scale(float(pivot))
    if shape.support == "clamped_le":
        b = beam_eigenvalue("cantilever", shape.n)
        return scale * _cantilever_dd(xc, b)
    if shape.support == "free_free":
        b = beam_eigenvalue("free_free", shape.n)
        sigma = (math.cosh(b) - math.cos(b)) / (math.sinh(b) - math.sin(b))
        bs = b * xc
        return scale * b * b * (np.cosh(bs) - np.cos(bs) - sigma * (np.sinh(bs) - np.sin(bs)))
    side, k = _pivot_mode(shape.n, float(pivot))
    b = beam_eigenvalue("cantilever", k)
    length = (1.0 - pivot) if side > 0 else pivot
    s = side * (xc - pivot) / length
    on = s > 0.0
    return np.where(on, scale * _cantilever_dd(np.where(on, s, 0.0), b) / (length * length), 0.0)


def _cantilever_dd(s, b):
    """d²/ds² of the cantilever shape cosh βs − cos βs − σ(sinh βs − sin βs)."""
    sigma = (math.cosh(b) + math.cos(b)) / (math.sinh(b) + math.sin(b))
    bs = b * s
    return b * b * (np.cosh(bs) + np.cos(bs) - sigma * (np.sinh(bs) + np.sin(bs)))


def mode_curvature(shape: ModeShape, xc, pivot: float = 0.25) -> np.ndarray:
    """d²φ/d(x/c)² of a mode shape at chord fractions ``xc`` (see the module docstring).

    Parameters
    ----------
    shape : ModeShape
        A shape of :mod:`ldvm_cosim.aero.modes` (or anything :func:`~ldvm_cosim.aero.modes.from_spec` takes).
    xc : array_like
        Chord fractions in [0, 1].
    pivot : float, optional
        x_p/c (for ``clamped_pivot`` modes).

    Returns
    -------
    ndarray
        φ'' (dimensionless): closed form for built-ins, the spline's for tables, a central difference
        of the slopes (step :data:`CURVATURE_STEP`, one-sided within a step of the ends) for callables.
    """
    shape = from_spec(shape)
    xc = np.asarray(xc, dtype=float)
    if isinstance(shape, Builtin):
        if shape.kind == "beam":
            return _beam_curvature(shape, xc, pivot)
        if shape.kind == "polynomial":
            n = shape.n
            return n * (n - 1) * xc ** (n - 2) if n >= 2 else np.zeros_like(xc)
        t = np.polynomial.chebyshev.Chebyshev.basis(shape.n)
        return 4.0 * t.deriv(2)(2.0 * xc - 1.0)
    if isinstance(shape, Table):
        return shape._spline(xc, 2)
    h = CURVATURE_STEP
    centre = np.clip(xc, h, 1.0 - h)
    lo, hi = centre - h, centre + h
    return (shape.slopes(hi, pivot) - shape.slopes(lo, pivot)) / (2.0 * h)


# ------------------------------------------------------------------------------------- distributions
def _distribution(name: str, value):
    """(kind, data) of a uniform value or a table over x/c; ``ValueError`` naming ``name``."""
    if isinstance(value, bool):
        raise ValueError(f"FlexiblePlate.{name} = {value!r}: must be a number or a table (x_over_c, values)")
    if isinstance(value, (int, float, np.floating, np.integer)):
        v = float(value)
        if not (math.isfinite(v) and v > 0):
            raise ValueError(f"FlexiblePlate.{name} = {value!r}: must be finite and > 0")
        return ("uniform", v)
    try:
        x, y = value
        x = np.asarray(x, dtype=float).ravel()
        y = np.asarray(y, dtype=float).ravel()
    except (TypeError, ValueError):
        raise ValueError(f"FlexiblePlate.{name} = {value!r}: must be a number or a table (x_over_c, values)") from None
    if x.size != y.size or x.size < 2:
        raise ValueError(f"FlexiblePlate.{name}: the table needs equal lengths >= 2 (got {x.size}, {y.size})")
    if not (np.all(np.isfinite(x)) and np.all(np.isfinite(y))):
        raise ValueError(f"FlexiblePlate.{name}: the table must be finite")
    if not np.all(np.diff(x) > 0):
        raise ValueError(f"FlexiblePlate.{name}: the table's x/c must be strictly increasing")
    if x[0] > 1e-12 or x[-1] < 1.0 - 1e-12:
        raise ValueError(f"FlexiblePlate.{name}: the table's x/c must cover [0, 1] (got [{x[0]!r}, {x[-1]!r}])")
    if not np.all(y > 0):
        raise ValueError(f"FlexiblePlate.{name}: the table's values must be > 0 (got min {float(y.min())!r})")
    return ("table", (tuple(float(v) for v in x), tuple(float(v) for v in y)))


def _evaluate(dist, xc):
    kind, data = dist
    if kind == "uniform":
        return np.full_like(xc, data)
    return np.interp(xc, data[0], data[1])


def _describe_motion(motion):
    if motion is None:
        return None
    if dataclasses.is_dataclass(motion):
        return {"type": type(motion).__name__, **{k: v for k, v in dataclasses.asdict(motion).items()
                                                  if isinstance(v, (int, float, str, bool))}}
    return {"type": type(motion).__name__, "name": getattr(motion, "__qualname__", repr(motion))}


def rigid_from_motion(motion, t: float) -> np.ndarray:
    """The rigid kinematics (:data:`RIGID_FIELDS`) of a prescribed motion at ``t``.

    Accelerations: exact for :class:`~ldvm_cosim.motion.Harmonic` and :class:`~ldvm_cosim.motion.Constant`,
    from ``motion.acceleration(t)`` (a BodyState-like with ``h``, ``alpha``, ``beta`` the accelerations) when the
    motion has one, else a central difference of the rates with step :data:`MOTION_FD_STEP`.
    """
    from ..motion import Constant, Harmonic

    s = motion(t)
    if isinstance(s, BodyState) is False:
        raise ValueError(f"FlexiblePlate: the motion gave {type(s).__name__}, not a BodyState")
    if isinstance(motion, Harmonic):
        w2 = motion.omega ** 2
        acc = [-w2 * (getattr(s, n) - getattr(motion, f"{n}_mean")) for n in ("h", "alpha", "beta")]
    elif isinstance(motion, Constant):
        acc = [0.0, 0.0, 0.0]
    elif callable(getattr(motion, "acceleration", None)):
        a = motion.acceleration(t)
        acc = [float(a.h), float(a.alpha), float(a.beta)]
    else:
        e = MOTION_FD_STEP
        p, m = motion(t + e), motion(t - e)
        acc = [(getattr(p, f"{n}_dot") - getattr(m, f"{n}_dot")) / (2 * e) for n in ("h", "alpha", "beta")]
    return np.array([s.h, s.alpha, s.beta, s.h_dot, s.alpha_dot, s.beta_dot, *acc], dtype=float)


def _real(owner, name, value):
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise ValueError(f"{owner}: {name} = {value!r}: not a real number") from None
    if not math.isfinite(v):
        raise ValueError(f"{owner}: {name} = {value!r}: must be finite")
    return v


class FlexiblePlate(NewmarkState):
    """An Euler–Bernoulli strip in the aerofoil's mode shapes (see the module docstring).

    Parameters
    ----------
    modes : sequence
        The mode shapes φ_j, as ``SolverConfig.modes`` takes them (ModeShape objects, built-in dicts,
        tables or callables); at least one.
    mass : float or (x_over_c, values)
        m, mass per unit chord and span [kg/m²], > 0 (table: linear between points, covering [0, 1]).
    stiffness : float or (x_over_c, values)
        EI per unit span [N·m], > 0 (same forms).
    damping : float or sequence of float, optional
        Modal damping ratios ζ_j ≥ 0 (one for all modes, or one per mode); default 0.
    chord, u_ref, rho : float, optional
        c [m], U [m/s], ρ [kg/m³]: the aerofoil's, to make ``Loads.q_force`` dimensional.
    pivot : float, optional
        x_p/c (heave is of the pivot, pitch about it; ``clamped_pivot`` modes are clamped there).
    hinge : float or None, optional
        x_b/c of the flap (for the flap's inertial forcing), or None.
    motion : callable or None, optional
        The prescribed rigid motion ``motion(t) -> BodyState`` (:mod:`ldvm_cosim.motion`); None: the
        rigid kinematics are given from outside (``step(..., rigid=...)``, ``set_rigid``), else at rest.
    n_quad : int, optional
        Gauss–Legendre points per piece of the chord (default 64).
    newmark : (float, float), optional
        Newmark's (γ, β), default (½, ¼): average acceleration.
    initial : BodyState, optional
        The state at t = 0 (only q, q̇ are the plate's; default rest).

    Raises
    ------
    ValueError
        Naming the parameter and its value, for anything out of range; also if M is not positive
        definite (linearly dependent or null shapes).
    """

    def __init__(self, modes, mass, stiffness, damping=0.0, *, chord: float = 1.0, u_ref: float = 1.0,
                 rho: float = 1.0, pivot: float = 0.25, hinge: float | None = None, motion=None,
                 n_quad: int = 64, newmark=(0.5, 0.25), initial: BodyState | None = None):
        if isinstance(modes, (str, bytes, dict)) or not hasattr(modes, "__iter__"):
            raise ValueError(f"FlexiblePlate.modes = {modes!r}: must be a sequence of mode shapes")
        self.modes = tuple(from_spec(m, j) for j, m in enumerate(modes))
        if not self.modes:
            raise ValueError("FlexiblePlate.modes = (): needs at least one mode")
        n = self.n_modes
        for name, v in (("chord", chord), ("u_ref", u_ref), ("rho", rho)):
            if not (isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v) and v > 0):
                raise ValueError(f"FlexiblePlate.{name} = {v!r}: must be finite and > 0")
        if not (isinstance(pivot, (int, float)) and 0.0 <= pivot <= 1.0):
            raise ValueError(f"FlexiblePlate.pivot = {pivot!r}: must be a chord fraction in [0, 1]")
        if hinge is not None and not (isinstance(hinge, (int, float)) and 0.0 < hinge < 1.0):
            raise ValueError(f"FlexiblePlate.hinge = {hinge!r}: must be None or in (0, 1)")
        if isinstance(n_quad, bool) or not isinstance(n_quad, (int, np.integer)) or not 4 <= n_quad <= 400:
            raise ValueError(f"FlexiblePlate.n_quad = {n_quad!r}: must be an integer in 4…400")
        try:
            gamma, beta = (float(v) for v in newmark)
        except (TypeError, ValueError):
            raise ValueError(f"FlexiblePlate.newmark = {newmark!r}: must be (gamma, beta)") from None
        if not (math.isfinite(gamma) and math.isfinite(beta) and gamma >= 0.5 and 2.0 * beta >= gamma):
            raise ValueError(f"FlexiblePlate.newmark = {newmark!r}: unconditional stability needs "
                             "2 beta >= gamma >= 1/2")
        self._mass_dist = _distribution("mass", mass)
        self._ei_dist = _distribution("stiffness", stiffness)
        if isinstance(damping, (int, float, np.floating)) and not isinstance(damping, bool):
            zeta = np.full(n, float(damping))
        else:
            try:
                zeta = np.asarray(damping, dtype=float).ravel()
            except (TypeError, ValueError):
                raise ValueError(f"FlexiblePlate.damping = {damping!r}: must be a number or one per mode") from None
            if zeta.size != n:
                raise ValueError(f"FlexiblePlate.damping = {damping!r}: needs {n} values (one per mode), "
                                 f"got {zeta.size}")
        for j, z in enumerate(zeta):
            if not (math.isfinite(z) and z >= 0):
                raise ValueError(f"FlexiblePlate.damping[{j}] = {float(z)!r}: must be finite and >= 0")
        if motion is not None and not callable(motion):
            raise ValueError(f"FlexiblePlate.motion = {motion!r}: must be a callable motion(t) -> BodyState or None")
        self.chord, self.u_ref, self.rho = float(chord), float(u_ref), float(rho)
        self.pivot = float(pivot)
        self.hinge = None if hinge is None else float(hinge)
        self.zeta = zeta
        self.motion = motion
        self.n_quad = int(n_quad)
        self.gamma, self.beta = gamma, beta
        self.semichord = 0.5 * self.chord
        self._assemble()
        q_ref = 0.5 * self.rho * self.u_ref ** 2 * self.chord ** 2
        self.load_scale = np.full(n, q_ref)
        self.newton_iterations = 0
        self._eff_cache = None
        self.reset(initial)

    # ------------------------------------------------------------------ construction
    @classmethod
    def from_config(cls, config, mass, stiffness, damping=0.0, **kwargs) -> "FlexiblePlate":
        """A plate in the modes of an aerofoil ``config``, with its chord, u_ref, rho, pivot and hinge.

        Parameters
        ----------
        config : SolverConfig
            The aerofoil's configuration (``modes`` must not be empty).
        mass, stiffness, damping
            As for :class:`FlexiblePlate`.
        **kwargs
            Further arguments (motion, n_quad, newmark, initial).

        Returns
        -------
        FlexiblePlate
        """
        if not config.modes:
            raise ValueError("FlexiblePlate.from_config: the aerofoil has no modes (SolverConfig.modes = ())")
        return cls(config.modes, mass, stiffness, damping, chord=config.chord, u_ref=config.u_ref,
                   rho=config.rho, pivot=config.pivot, hinge=config.hinge, **kwargs)

    @property
    def n_modes(self) -> int:
        """The number of modes N."""
        return len(self.modes)

    def _breaks(self):
        pts = {0.0, 1.0}
        for m in self.modes:
            pts.update(b for b in getattr(m, "breaks", ()) if 0.0 < b < 1.0)
            if isinstance(m, Builtin) and m.support == "clamped_pivot" and 0.0 < self.pivot < 1.0:
                pts.add(self.pivot)
        if 0.0 < self.pivot < 1.0:
            pts.add(self.pivot)
        if self.hinge is not None:
            pts.add(self.hinge)
        for dist in (self._mass_dist, self._ei_dist):
            if dist[0] == "table":
                pts.update(x for x in dist[1][0] if 0.0 < x < 1.0)
        return np.array(sorted(pts))

    def quadrature(self):
        """(ξ, w): the Gauss–Legendre points and weights on [0, 1], split at the breaks."""
        g, w = np.polynomial.legendre.leggauss(self.n_quad)
        xs, ws = [], []
        br = self._breaks()
        for a, b in zip(br[:-1], br[1:]):
            xs.append(a + 0.5 * (b - a) * (g + 1.0))
            ws.append(0.5 * (b - a) * w)
        return np.concatenate(xs), np.concatenate(ws)

    def _assemble(self):
        c = self.chord
        xi, w = self.quadrature()
        self._xi, self._w = xi, w
        phi = np.array([m.values(xi, self.pivot) for m in self.modes])
        dd = np.array([mode_curvature(m, xi, self.pivot) for m in self.modes])
        if not (np.all(np.isfinite(phi)) and np.all(np.isfinite(dd))):
            raise ValueError("FlexiblePlate.modes: a shape or its curvature is not finite on the chord")
        m_x = _evaluate(self._mass_dist, xi)
        ei_x = _evaluate(self._ei_dist, xi)
        mm = c ** 3 * (phi * (w * m_x)) @ phi.T
        kk = (dd * (w * ei_x)) @ dd.T / c
        mm = 0.5 * (mm + mm.T)
        kk = 0.5 * (kk + kk.T)
        try:
            np.linalg.cholesky(mm)
        except np.linalg.LinAlgError:
            raise ValueError("FlexiblePlate.modes: the mass matrix is not positive definite "
                             "(a null shape, or shapes that are linearly dependent)") from None
        self.mass_matrix, self.stiffness_matrix = mm, kk
        self.damping_matrix = np.diag(2.0 * self.zeta * np.sqrt(np.clip(np.diag(kk), 0.0, None) * np.diag(mm)))
        s_h = c ** 2 * (phi * (w * m_x)).sum(axis=1)
        s_a = -c ** 3 * (phi * (w * m_x * (xi - self.pivot))).sum(axis=1)
        if self.hinge is not None:
            arm = np.where(xi > self.hinge, xi - self.hinge, 0.0)
            s_b = -c ** 3 * (phi * (w * m_x * arm)).sum(axis=1)
        else:
            s_b = np.zeros(self.n_modes)
        self.coupling = np.stack([s_h, s_a, s_b], axis=1)   # (N, 3): Q_inertial = −coupling @ [ḧ, α̈, β̈]
        self._minv = np.linalg.inv(mm)

    def natural_frequencies(self) -> np.ndarray:
        """In-vacuo natural frequencies √eig(K, M) [rad/time], ascending."""
        from scipy.linalg import eigh

        w2 = eigh(self.stiffness_matrix, self.mass_matrix, eigvals_only=True)
        return np.sqrt(np.clip(w2, 0.0, None))

    def description(self) -> dict:
        """Plain data that defines this plate (stored in its state blobs)."""
        return {"kind": _KIND, "modes": [m.as_dict() for m in self.modes],
                "mass": list(self._mass_dist), "stiffness": list(self._ei_dist), "damping": self.zeta.tolist(),
                "chord": self.chord, "u_ref": self.u_ref, "rho": self.rho, "pivot": self.pivot,
                "hinge": self.hinge, "motion": _describe_motion(self.motion), "n_quad": self.n_quad,
                "newmark": [self.gamma, self.beta]}

    # ------------------------------------------------------------------ state
    def reset(self, initial: BodyState | None = None, loads=None) -> None:
        """Back to t = 0 at ``initial`` (default rest), with the force ``loads`` acting (default 0).

        Parameters
        ----------
        initial : BodyState, optional
            q, q̇ at t = 0 (empty: zeros). With a prescribed motion its h, α, β and rates must be the
            motion's at t = 0; without one they are taken as the rigid state (accelerations 0).
        loads : loads-like or array_like, optional
            The aerodynamic force at t = 0 (see :meth:`generalised_force`).

        Raises
        ------
        ValueError
            If ``initial`` is not a BodyState, has the wrong number of modes, is not finite, or
            disagrees with the prescribed motion at t = 0; the state is then unchanged.
        """
        body = initial if initial is not None else BodyState()
        if not isinstance(body, BodyState):
            raise ValueError(f"FlexiblePlate.reset: initial must be a BodyState, got {type(body).__name__}")
        n = self.n_modes
        q = np.array(body.q, dtype=float) if body.q else np.zeros(n)
        v = np.array(body.q_dot, dtype=float) if body.q_dot else np.zeros(n)
        if q.size != n or v.size != n:
            raise ValueError(f"FlexiblePlate.reset: initial q and q_dot need {n} entries "
                             f"(got {q.size}, {v.size})")
        if not (np.all(np.isfinite(q)) and np.all(np.isfinite(v))):
            raise ValueError(f"FlexiblePlate.reset: the initial state must be finite, got {body!r}")
        given = np.array([body.h, body.alpha, body.beta, body.h_dot, body.alpha_dot, body.beta_dot])
        if self.motion is not None:
            rigid = rigid_from_motion(self.motion, 0.0)
            if initial is not None and np.max(np.abs(given - rigid[:6])) > 1e-12 * (1.0 + np.max(np.abs(rigid[:6]))):
                raise ValueError(f"FlexiblePlate.reset: initial h, alpha, beta and rates {given.tolist()} are not "
                                 f"the prescribed motion's at t = 0 {rigid[:6].tolist()}")
        else:
            rigid = np.concatenate([given, np.zeros(3)])
        f = np.zeros(n) if loads is None else self.generalised_force(loads)
        self._t, self._n = 0.0, 0
        self._x, self._v, self._f, self._r = q, v, f, rigid
        self._dq = np.zeros(n)
        self._acc = {"work_aero": 0.0, "work_inertial": 0.0, "dissipated": 0.0, "energy0": 0.0}
        self._acc["energy0"] = self.energy()

    @property
    def rigid(self) -> np.ndarray:
        """The rigid kinematics now (:data:`RIGID_FIELDS`, a copy)."""
        return self._r.copy()

    def inertial_force(self, rigid=None) -> np.ndarray:
        """Q_inertial = −(S_h ḧ + S_α α̈ + S_β β̈) for ``rigid`` (default: now)."""
        r = self._r if rigid is None else rigid
        return -self.coupling @ r[6:9]

    @property
    def acceleration(self) -> np.ndarray:
        """q̈ = M⁻¹(Q_aero + Q_inertial − C q̇ − K q) now."""
        return self._accel(self._x, self._v, self._f + self.inertial_force())

    def _accel(self, q, v, f):
        return self._minv @ (f - self.damping_matrix @ v - self.stiffness_matrix @ q)

    def body_state(self) -> BodyState:
        """The motion now: the rigid h, α, β (and rates) and the plate's q, q̇."""
        r = self._r
        return BodyState(alpha=float(r[1]), alpha_dot=float(r[4]), h=float(r[0]), h_dot=float(r[3]),
                         beta=float(r[2]), beta_dot=float(r[5]),
                         q=tuple(float(x) for x in self._x), q_dot=tuple(float(x) for x in self._v))

    def get_state(self) -> bytes:
        """Everything (t, q, q̇, Q, the rigid kinematics, the energy accounts) as bytes; bitwise."""
        return pack(self.description(), {"time": self._t, "step": self._n, **self._acc},
                    {"q": self._x, "v": self._v, "f": self._f, "rigid": self._r, "dq": self._dq})

    def set_state(self, blob: bytes) -> None:
        """Restore a state of :meth:`get_state`; ``ValueError`` if it is another plate's."""
        desc, s, arr = unpack(blob)
        if desc != json.loads(json.dumps(self.description(), sort_keys=True)):
            raise ValueError("FlexiblePlate.set_state: the state was made by a different plate")
        self._t, self._n = float(s["time"]), int(s["step"])
        self._acc = {k: float(s[k]) for k in ("work_aero", "work_inertial", "dissipated", "energy0")}
        self._x, self._v, self._f = arr["q"].copy(), arr["v"].copy(), arr["f"].copy()
        self._r, self._dq = arr["rigid"].copy(), arr["dq"].copy()

    # ------------------------------------------------------------------ forces
    def generalised_force(self, loads) -> np.ndarray:
        """Q_aero,j = ½ρU²c²·C_Qj from a loads-like ``q_force``, or an array taken as Q_aero.

        Parameters
        ----------
        loads : loads-like or array_like
            An aerofoil ``Loads`` (its ``q_force``, N entries) or an array of N forces [N·m/m].

        Returns
        -------
        ndarray
            Q_aero (a new array).

        Raises
        ------
        ValueError
            If the number of entries is not N or a value is not finite.
        """
        if hasattr(loads, "q_force"):
            cq = np.array([float(v) for v in loads.q_force])
            if cq.size != self.n_modes:
                raise ValueError(f"FlexiblePlate: loads.q_force has {cq.size} entries, the plate has "
                                 f"{self.n_modes} modes")
            f = cq * self.load_scale
        else:
            try:
                f = np.array(loads, dtype=float).reshape(-1)
            except (TypeError, ValueError):
                raise ValueError(f"FlexiblePlate: loads = {loads!r}: not loads-like or a force vector") from None
            if f.size != self.n_modes:
                raise ValueError(f"FlexiblePlate: a force vector needs {self.n_modes} components, got {f.size}")
        if not np.all(np.isfinite(f)):
            raise ValueError(f"FlexiblePlate: the aerodynamic loads are not finite: {f!r}")
        return f

    def _check_rigid(self, rigid):
        try:
            r = np.array(rigid, dtype=float).reshape(-1)
        except (TypeError, ValueError):
            raise ValueError(f"FlexiblePlate: rigid = {rigid!r}: needs {len(RIGID_FIELDS)} numbers "
                             f"{RIGID_FIELDS}") from None
        if r.size != len(RIGID_FIELDS) or not np.all(np.isfinite(r)):
            raise ValueError(f"FlexiblePlate: rigid = {rigid!r}: needs {len(RIGID_FIELDS)} finite numbers "
                             f"{RIGID_FIELDS}")
        return r

    def set_loads(self, loads) -> None:
        """Replace the aerodynamic force acting now; the last step's work is re-booked with it."""
        f = self.generalised_force(loads)
        self._acc["work_aero"] += 0.5 * float((f - self._f) @ self._dq)
        self._f = f

    def set_rigid(self, rigid) -> None:
        """Replace the rigid kinematics now (:data:`RIGID_FIELDS`); the last step's inertial work is re-booked.

        Raises
        ------
        ValueError
            With a prescribed motion (it owns the rigid kinematics), or for a bad vector.
        """
        if self.motion is not None:
            raise ValueError("FlexiblePlate.set_rigid: the rigid motion is prescribed")
        r = self._check_rigid(rigid)
        df = self.inertial_force(r) - self.inertial_force()
        self._acc["work_inertial"] += 0.5 * float(df @ self._dq)
        self._r = r

    # ------------------------------------------------------------------ energy
    def energy(self) -> float:
        """½ q̇ᵀM q̇ + ½ qᵀK q now (the relative motion's kinetic and strain energy) [J/m]."""
        v, q = self._v, self._x
        return 0.5 * float(v @ self.mass_matrix @ v) + 0.5 * float(q @ self.stiffness_matrix @ q)

    def energy_balance(self) -> dict:
        """The energy accounts since t = 0 [J/m].

        Returns
        -------
        dict
            ``energy`` (now), ``delta_energy`` (since t = 0), ``work_aero``, ``work_inertial``,
            ``dissipated`` (≥ 0) and ``residual`` = work_aero + work_inertial − delta_energy − dissipated.
        """
        e = self.energy()
        a = self._acc
        de = e - a["energy0"]
        return {"energy": e, "delta_energy": de, "work_aero": a["work_aero"], "work_inertial": a["work_inertial"],
                "dissipated": a["dissipated"], "residual": a["work_aero"] + a["work_inertial"] - de - a["dissipated"]}

    def static_deflection(self, loads) -> np.ndarray:
        """q = K⁻¹ Q_aero: the static response to ``loads`` (K must be non-singular)."""
        return np.linalg.solve(self.stiffness_matrix, self.generalised_force(loads))

    def deflection(self, xc, q=None) -> np.ndarray:
        """η_def(x) = c Σ q_j φ_j(x/c) [m] at chord fractions ``xc`` (default q: now)."""
        q = self._x if q is None else np.asarray(q, dtype=float)
        xc = np.asarray(xc, dtype=float)
        return self.chord * sum(qj * m.values(xc, self.pivot) for qj, m in zip(q, self.modes))

    # ------------------------------------------------------------------ the step
    def step(self, loads, dt: float, rigid=None) -> BodyState:
        """Advance by ``dt`` with ``loads`` acting at the end of the step.

        Parameters
        ----------
        loads : loads-like or array_like
            The aerodynamic force at t + dt (see :meth:`generalised_force`).
        dt : float
            The step, finite and > 0.
        rigid : array_like, optional
            The rigid kinematics at t + dt (:data:`RIGID_FIELDS`), when not prescribed; default: as now.

        Returns
        -------
        BodyState
            The motion at t + dt.

        Raises
        ------
        ValueError
            For bad input (naming it), or a non-finite motion; the state is then unchanged.
        """
        dt = self._step_size(dt)
        f1 = self.generalised_force(loads)
        if self.motion is not None:
            if rigid is not None:
                raise ValueError("FlexiblePlate.step: rigid given, but the rigid motion is prescribed")
            r1 = rigid_from_motion(self.motion, self._t + dt)
            if not np.all(np.isfinite(r1)):
                raise ValueError(f"FlexiblePlate.step: the prescribed motion is not finite at t = {self._t + dt!r}")
        elif rigid is None:
            r1 = self._r.copy()
        else:
            r1 = self._check_rigid(rigid)
        q0, v0 = self._x, self._v
        fi0, fi1 = self.inertial_force(self._r), self.inertial_force(r1)
        q_hat, v_hat = self._predict(dt, self._accel(q0, v0, self._f + fi0))
        k_eff = self._effective(dt)
        rhs = f1 + fi1 - self.damping_matrix @ v_hat
        q1 = np.linalg.solve(k_eff + self.stiffness_matrix, rhs + k_eff @ q_hat)
        _, v1 = self._correct(dt, q1, q_hat, v_hat)
        if not (np.all(np.isfinite(q1)) and np.all(np.isfinite(v1))):
            raise ValueError(f"FlexiblePlate.step: the motion is not finite at t = {self._t + dt!r}")
        dq = q1 - q0
        c = self.damping_matrix
        acc = dict(self._acc)
        acc["work_aero"] += 0.5 * float((self._f + f1) @ dq)
        acc["work_inertial"] += 0.5 * float((fi0 + fi1) @ dq)
        acc["dissipated"] += 0.5 * float((c @ v0 + c @ v1) @ dq)
        self._x, self._v, self._f, self._r, self._dq, self._acc = q1, v1, f1, r1, dq, acc
        self._t += dt
        self._n += 1
        return self.body_state()

    def __repr__(self) -> str:
        return f"FlexiblePlate(n_modes = {self.n_modes}, t = {self._t:.6g}, q = {self._x.tolist()})"


class SectionWithPlate:
    """A typical section carrying a flexible plate: h, α (β) from the section, q, q̇ from the plate.

    Both take the same aerofoil loads (the section its lift, moment and hinge moment; the plate its
    ``q_force``). The plate's modes are driven by the section's rigid acceleration (base excitation,
    Q_inertial of :class:`FlexiblePlate`); the modes' reaction on the section is neglected (the section's
    mass matrix is its own): exact when the plate's S_h = S_α = S_β = 0 (the free–free modes of a uniform
    plate), a one-way approximation otherwise. The generalised force is [section's Q, plate's Q_aero].

    Parameters
    ----------
    section : TypicalSection
        The rigid motion.
    plate : FlexiblePlate
        The modes (without a prescribed motion; same chord, u_ref and rho).

    Raises
    ------
    ValueError
        If the plate has a prescribed motion or another chord, u_ref or rho.
    """

    def __init__(self, section, plate: FlexiblePlate):
        if plate.motion is not None:
            raise ValueError("SectionWithPlate: the plate must not have a prescribed motion (the section gives it)")
        for name in ("chord", "u_ref", "rho"):
            if abs(getattr(section, name) - getattr(plate, name)) > 1e-12 * getattr(plate, name):
                raise ValueError(f"SectionWithPlate: section {name} = {getattr(section, name)!r} but plate "
                                 f"{name} = {getattr(plate, name)!r}")
        self.section, self.plate = section, plate
        self._ns = section.ndof
        self.semichord = section.semichord
        self.load_scale = np.concatenate([np.asarray(section.load_scale, dtype=float), plate.load_scale])

    def _rigid(self) -> np.ndarray:
        x, v, a = self.section.displacement, self.section.velocity, self.section.acceleration
        pad = lambda y: np.concatenate([y, np.zeros(3 - y.size)])  # noqa: E731
        x, v, a = pad(x), pad(v), pad(a)
        return np.concatenate([x, v, a])

    def _split(self, loads):
        if hasattr(loads, "lift"):
            return loads, loads
        f = np.asarray(loads, dtype=float).reshape(-1)
        if f.size != self._ns + self.plate.n_modes:
            raise ValueError(f"SectionWithPlate: a force vector needs {self._ns + self.plate.n_modes} components, "
                             f"got {f.size}")
        return f[: self._ns], f[self._ns:]

    @property
    def time(self) -> float:
        """The time now."""
        return self.section.time

    @property
    def force(self) -> np.ndarray:
        """[section's Q, plate's Q_aero] now."""
        return np.concatenate([self.section.force, self.plate.force])

    def generalised_force(self, loads) -> np.ndarray:
        """[section's Q, plate's Q_aero] of ``loads`` (loads-like, or an array of both)."""
        ls, lp = self._split(loads)
        return np.concatenate([self.section.generalised_force(ls), self.plate.generalised_force(lp)])

    def body_state(self) -> BodyState:
        """h, α, β from the section, q, q̇ from the plate."""
        p = self.plate.body_state()
        return self.section.body_state().replace(q=p.q, q_dot=p.q_dot)

    def reset(self, initial: BodyState | None = None, loads=None) -> None:
        """Both back to t = 0 at ``initial``; the plate's rigid kinematics from the section."""
        body = initial if initial is not None else BodyState()
        ls, lp = (None, None) if loads is None else self._split(loads)
        rigid_body = body.replace(q=(), q_dot=())
        self.section.reset(rigid_body, ls)
        self.plate.reset(BodyState(q=body.q, q_dot=body.q_dot), lp)
        self.plate._r = self._rigid()

    def set_loads(self, loads) -> None:
        """Both take ``loads`` as acting now (the plate's rigid acceleration follows the section's)."""
        ls, lp = self._split(loads)
        self.section.set_loads(ls)
        self.plate.set_loads(lp)
        self.plate.set_rigid(self._rigid())

    def step(self, loads, dt: float) -> BodyState:
        """The section steps, then the plate with the section's kinematics at t + dt."""
        ls, lp = self._split(loads)
        self.plate.generalised_force(lp)          # refuse bad plate loads before the section moves
        saved = self.section.get_state()
        self.section.step(ls, dt)
        try:
            self.plate.step(lp, dt, rigid=self._rigid())
        except BaseException:
            self.section.set_state(saved)
            raise
        return self.body_state()

    def get_state(self) -> bytes:
        """Both states, bitwise."""
        a, b = self.section.get_state(), self.plate.get_state()
        return len(a).to_bytes(8, "little") + a + b

    def set_state(self, blob: bytes) -> None:
        """Restore a state of :meth:`get_state`."""
        n = int.from_bytes(blob[:8], "little")
        self.section.set_state(blob[8: 8 + n])
        self.plate.set_state(blob[8 + n:])
