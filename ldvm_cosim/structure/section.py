"""The typical section in the time domain: plunge, pitch and flap with its own step call.

A rigid aerofoil of semichord b = c/2 on a heave spring and a torsion spring at the pivot (elastic
axis), optionally with a flap on a torsion spring at the hinge, described by the non-dimensional
:class:`~ldvm_cosim.structure.parameters.SectionParameters` and made dimensional by the aerofoil's
chord c, reference speed U and density ρ (those of the :class:`~ldvm_cosim.SolverConfig`) and by the
speed index U* = U/(b ω_α), which fixes the pitch frequency ω_α = U/(b U*).

**Signs and units (docs/formulation.md §1, the aerofoil's).** Displacements x = [h, α, β] (β only with a flap):
h heave of the pivot, positive **up** [length, the chord's unit]; α pitch, nose-up [rad]; β flap,
trailing-edge down [rad]. Time in the aerofoil's unit (c/U when non-dimensional). The generalised
aerodynamic forces are Q = [lift (up) [force/span], moment about the pivot (nose-up) [force·length/span],
hinge moment (+β sense) [force·length/span]] — the ``lift``, ``moment`` and ``hinge_moment`` of the
aerofoil's :class:`~ldvm_cosim.Loads`, dimensional with the same c, U, ρ.

**Equations.** With D = diag(b, 1, 1) and the non-dimensional matrices of ``SectionParameters`` taken
with ``heave_up=True``,

    M ẍ + C ẋ + f(x) = Q,   M = m b² D⁻¹ M̄ D⁻¹,   C = m b² ω_α D⁻¹ C̄ D⁻¹,   K = m b² ω_α² D⁻¹ K̄ D⁻¹,

m = μπρb². K is diagonal, and each DOF has its own restoring law (:class:`Spring`):
f_i(x_i) = K_ii s_i g_i(x_i/s_i), with s = (b, 1, 1) so that heave enters in semichords (h/b) and the
angles in radians, and g(q) = e + κ e³, e = q − clip(q, −δ, δ): linear (κ = δ = 0), with cubic
stiffening κ ≥ 0 and a symmetric freeplay of half-width δ ≥ 0 (no stiffness for |q| < δ).

**Time integration.** Newmark's method, average acceleration by default (γ = ½, β = ¼: the
trapezoidal rule, unconditionally stable, second order and without numerical damping, so that the
neutral stability of a flutter point is not moved by the integrator). A step from t to t + dt solves

    M a₁ + C v₁ + f(x₁) = Q₁,  x₁ = x̂ + β dt² a₁,  v₁ = v̂ + γ dt a₁,
    x̂ = x₀ + dt v₀ + (½ − β) dt² a₀,  v̂ = v₀ + (1 − γ) dt a₀,

for x₁. With linear springs this is one linear solve; otherwise Newton's method with a backtracking
line search on the strictly convex potential whose gradient is the residual (f is monotone when
κ ≥ 0), which converges from any start, also across the kinks of a freeplay.

**State (explicit).** (t, x, ẋ, Q): time, displacement, velocity and the generalised force acting
at t. The acceleration is derived, a = M⁻¹(Q − C ẋ − f(x)). ``step(loads, dt)`` takes the loads
acting at the **end** of the step (the aerofoil's answer at t + dt, or a master's prediction of it)
and returns the motion at t + dt as a :class:`~ldvm_cosim.BodyState` — what the aerofoil's ``step``
takes. ``set_loads(loads)`` replaces the force acting now (a staggered master that predicted the
loads gives the structure the aerofoil's actual answer). ``get_state()`` / ``set_state(bytes)``
save and restore everything, bitwise.
"""

from __future__ import annotations

import json
import math
from dataclasses import asdict, dataclass

import numpy as np

from ..aero.state import BodyState
from ..aero.statefile import pack, unpack
from .newmark_state import NewmarkState
from .newton import solve_convex
from .parameters import SectionParameters

__all__ = ["Spring", "TypicalSection", "check_aerofoil_matches", "speed_index_to_omega_alpha"]

_KIND = "typical_section"


def speed_index_to_omega_alpha(speed_index: float, chord: float = 1.0, u_ref: float = 1.0) -> float:
    """The pitch frequency ω_α that a speed index U* = U/(bω_α) gives, b = chord/2.

    Parameters
    ----------
    speed_index : float
        U* = U/(bω_α), finite and > 0.
    chord : float, optional
        c [length], default 1.
    u_ref : float, optional
        U [length/time], default 1.

    Returns
    -------
    float
        ω_α = U/(b U*) [rad/time]. Non-dimensional (c = U = 1): ω_α = 2/U*.

    Raises
    ------
    ValueError
        If ``speed_index`` is not finite and > 0.
    """
    if not (math.isfinite(speed_index) and speed_index > 0):
        raise ValueError(f"speed index U* = {speed_index!r}: must be finite and > 0")
    return u_ref / (0.5 * chord * speed_index)


@dataclass(frozen=True)
class Spring:
    """Restoring law of one degree of freedom, over its linear stiffness.

    g(q) = e + ``cubic``·e³ with e = q − clip(q, −``freeplay``, ``freeplay``); q in semichords for
    the heave (h/b) and in radians for pitch and flap.

    Parameters
    ----------
    cubic : float, optional
        κ ≥ 0, the cubic stiffening [1/unit²]; default 0.
    freeplay : float, optional
        δ ≥ 0, the half-width of the gap in which the spring carries no load [unit]; default 0.

    Raises
    ------
    ValueError
        If either is not a finite number ≥ 0.
    """

    cubic: float = 0.0
    freeplay: float = 0.0

    def __post_init__(self):
        """Check that ``cubic`` and ``freeplay`` are finite numbers ≥ 0."""
        for name in ("cubic", "freeplay"):
            v = getattr(self, name)
            if not (isinstance(v, (int, float)) and math.isfinite(v) and v >= 0):
                raise ValueError(f"Spring.{name} = {v!r}: must be a finite number >= 0")

    @property
    def is_linear(self) -> bool:
        """Whether g(q) = q (no cubic term, no freeplay)."""
        return self.cubic == 0.0 and self.freeplay == 0.0

    def engaged(self, q: float) -> float:
        """e: the deflection beyond the freeplay, q − clip(q, −δ, δ)."""
        d = self.freeplay
        return q - min(max(q, -d), d)

    def force(self, q: float) -> float:
        """g(q) = e + κ e³."""
        e = self.engaged(q)
        return e + self.cubic * e**3

    def tangent(self, q: float) -> float:
        """dg/dq = 1 + 3κe² (0 inside the freeplay; the right-hand value at its edges)."""
        if abs(q) < self.freeplay:
            return 0.0
        e = self.engaged(q)
        return 1.0 + 3.0 * self.cubic * e * e

    def energy(self, q: float) -> float:
        """G(q) = ∫₀^q g: e²/2 + κ e⁴/4."""
        e = self.engaged(q)
        return 0.5 * e * e + 0.25 * self.cubic * e**4


def _as_springs(springs, ndof: int) -> tuple[Spring, ...]:
    """One :class:`Spring` per DOF from ``None`` (all linear), a dict keyed by "h", "alpha", "beta"
    (missing DOFs linear) or a sequence of ``ndof`` entries; ``ValueError`` for unknown DOFs or a wrong
    count.
    """
    if springs is None:
        return (Spring(),) * ndof
    if isinstance(springs, dict):
        names = ("h", "alpha", "beta")[:ndof]
        bad = sorted(set(springs) - set(names))
        if bad:
            raise ValueError(f"springs: unknown degrees of freedom {bad}; this section has {list(names)}")
        return tuple(_spring(springs.get(n, Spring()), n) for n in names)
    springs = tuple(springs)
    if len(springs) != ndof:
        raise ValueError(f"springs: {len(springs)} given, the section has {ndof} degrees of freedom")
    return tuple(_spring(s, ("h", "alpha", "beta")[i]) for i, s in enumerate(springs))


def _spring(s, name) -> Spring:
    """A :class:`Spring` from a Spring or a dict(cubic=..., freeplay=...); ``ValueError`` otherwise."""
    if isinstance(s, Spring):
        return s
    if isinstance(s, dict):
        bad = sorted(set(s) - {"cubic", "freeplay"})
        if bad:
            raise ValueError(f"springs[{name!r}]: unknown keys {bad}; known: ['cubic', 'freeplay']")
        return Spring(**s)
    raise ValueError(f"springs[{name!r}] = {s!r}: give a Spring or a dict(cubic=..., freeplay=...)")


class TypicalSection(NewmarkState):
    """Time-domain typical section (see the module docstring for the equations, signs and units).

    Parameters
    ----------
    params : SectionParameters
        The non-dimensional section (:class:`SectionParameters`).
    speed_index : float, optional
        U* = U/(bω_α); sets ω_α = u_ref/(b U*). Give this or ``omega_alpha``.
    omega_alpha : float, optional
        The uncoupled pitch frequency ω_α [rad per time unit].
    chord, u_ref, rho : float, optional
        The aerofoil's chord c (b = c/2), reference speed and fluid density (those of its
        ``SolverConfig``, so that its dimensional loads are the forces here); default 1 each.
    springs : sequence of Spring or dict, optional
        Restoring laws per DOF: a sequence of :class:`Spring` (h, α(, β)) or a dict keyed by
        "h", "alpha", "beta"; default linear.
    initial : BodyState, optional
        The state at t = 0 (a :class:`BodyState`: α, α̇, h, ḣ, β, β̇), default rest at zero.
    newmark : tuple of float, optional
        (γ, β) of Newmark's method; default (½, ¼), average acceleration. Unconditional stability
        needs 2β ≥ γ ≥ ½.
    newton_tol : float, optional
        Newton's method stops when every residual component is within ``newton_tol`` times its scale
        (default 1e-12).
    max_newton : int, optional
        The most Newton iterations of a step (default 60).

    Attributes
    ----------
    mass_matrix, damping_matrix, stiffness_matrix : ndarray
        The dimensional M, C, K for x = [h, α(, β)], h positive up.
    load_scale : ndarray
        Reference magnitudes of Q: ½ρU²c for the lift, ½ρU²c² for the moments (Q / load_scale are
        the coefficients Cl, Cm, Ch).
    newton_iterations : int
        Newton iterations of the last step (0: linear solve).
    omega_alpha, speed_index, semichord : float
        ω_α, U* and b.

    Raises
    ------
    ValueError
        If ``params`` is not :class:`SectionParameters`, if chord, u_ref or rho is not finite and > 0,
        unless exactly one of ``speed_index`` and ``omega_alpha`` is given (finite and > 0), if
        ``newmark`` is not unconditionally stable, or if ``springs`` or ``initial`` is invalid.
    """

    def __init__(self, params: SectionParameters, speed_index: float | None = None, *,
                 omega_alpha: float | None = None, chord: float = 1.0, u_ref: float = 1.0, rho: float = 1.0,
                 springs=None, initial: BodyState | None = None, newmark: tuple[float, float] = (0.5, 0.25),
                 newton_tol: float = 1e-12, max_newton: int = 60):
        if not isinstance(params, SectionParameters):
            raise ValueError(f"TypicalSection: params must be SectionParameters, got {type(params).__name__}")
        for name, v in (("chord", chord), ("u_ref", u_ref), ("rho", rho)):
            if not (math.isfinite(v) and v > 0):
                raise ValueError(f"TypicalSection: {name} = {v!r}: must be finite and > 0")
        if (speed_index is None) == (omega_alpha is None):
            raise ValueError("TypicalSection: give exactly one of speed_index (U*) and omega_alpha")
        if omega_alpha is None:
            omega_alpha = speed_index_to_omega_alpha(speed_index, chord, u_ref)
        elif not (math.isfinite(omega_alpha) and omega_alpha > 0):
            raise ValueError(f"TypicalSection: omega_alpha = {omega_alpha!r}: must be finite and > 0")
        gamma, beta = (float(x) for x in newmark)
        if not (gamma >= 0.5 and 2.0 * beta >= gamma):
            raise ValueError(f"TypicalSection: newmark = {newmark!r}: unconditional stability needs "
                             "2 beta >= gamma >= 1/2")
        self.params = params
        self.chord, self.u_ref, self.rho = float(chord), float(u_ref), float(rho)
        self.semichord = 0.5 * self.chord
        self.omega_alpha = float(omega_alpha)
        self.speed_index = self.u_ref / (self.semichord * self.omega_alpha)
        self.springs = _as_springs(springs, params.ndof)
        self.gamma, self.beta = gamma, beta
        self.newton_tol, self.max_newton = float(newton_tol), int(max_newton)
        self.ndof = params.ndof

        b, wa = self.semichord, self.omega_alpha
        mass = params.mu * math.pi * self.rho * b * b
        dinv = np.diag([1.0 / b] + [1.0] * (self.ndof - 1))
        scale = mass * b * b
        self.mass_matrix = scale * dinv @ params.mass_matrix(heave_up=True) @ dinv
        self.damping_matrix = scale * wa * dinv @ params.damping_matrix() @ dinv
        self.stiffness_matrix = scale * wa * wa * dinv @ params.stiffness_matrix() @ dinv
        self._k_diag = np.diag(self.stiffness_matrix).copy()
        self._unit = np.array([b] + [1.0] * (self.ndof - 1))   # s: heave in semichords
        self._linear = all(s.is_linear for s in self.springs)
        self._minv = np.linalg.inv(self.mass_matrix)
        self._eff_cache: tuple[float, np.ndarray] | None = None
        q_ref = 0.5 * self.rho * self.u_ref**2
        #: reference magnitudes of Q: ½ρU²c for the lift, ½ρU²c² for the moments (Q / load_scale
        #: are the coefficients Cl, Cm, Ch)
        self.load_scale = np.array([q_ref * self.chord] + [q_ref * self.chord**2] * (self.ndof - 1))
        self.newton_iterations = 0       # Newton iterations of the last step (0: linear solve)
        self.reset(initial)

    # ------------------------------------------------------------------ construction helpers
    @classmethod
    def for_aerofoil(cls, params: SectionParameters, config, speed_index: float, **kwargs) -> "TypicalSection":
        """A section scaled by the aerofoil ``config``'s chord, u_ref and rho, at speed index U*.

        Parameters
        ----------
        params : SectionParameters
            The non-dimensional section.
        config : SolverConfig
            The aerofoil's configuration (chord, u_ref, rho, pivot, hinge).
        speed_index : float
            U* = U/(bω_α).
        **kwargs
            Further arguments of :class:`TypicalSection` (springs, initial, newmark, ...).

        Returns
        -------
        TypicalSection

        Raises
        ------
        ValueError
            If the config's pivot and hinge are not the section's (x_p/c = (1 + a)/2, x_b/c = (1 + c)/2);
            the message names the mismatch.
        """
        check_aerofoil_matches(params, config)
        return cls(params, speed_index, chord=config.chord, u_ref=config.u_ref, rho=config.rho, **kwargs)

    # ------------------------------------------------------------------ state
    def reset(self, initial: BodyState | None = None, loads=None) -> None:
        """Back to t = 0 at ``initial`` (default rest), with the force ``loads`` acting (default 0).

        Parameters
        ----------
        initial : BodyState, optional
            The motion at t = 0 (α [rad], h [length] up, β [rad] and their rates); β and β̇ must be 0
            without a flap.
        loads : loads-like or array_like, optional
            The generalised force acting at t = 0 (see :meth:`generalised_force`).

        Raises
        ------
        ValueError
            If ``initial`` is not a :class:`BodyState`, is not finite, or moves a flap the section lacks.
        """
        body = initial or BodyState()
        if not isinstance(body, BodyState):
            raise ValueError(f"TypicalSection.reset: initial must be a BodyState, got {type(body).__name__}")
        values = [body.h, body.alpha, body.beta][: self.ndof]
        rates = [body.h_dot, body.alpha_dot, body.beta_dot][: self.ndof]
        if self.ndof == 2 and (body.beta != 0.0 or body.beta_dot != 0.0):
            raise ValueError("TypicalSection.reset: this section has no flap; beta and beta_dot must be 0")
        x, v = np.array(values, dtype=float), np.array(rates, dtype=float)
        if not (np.all(np.isfinite(x)) and np.all(np.isfinite(v))):
            raise ValueError(f"TypicalSection.reset: the initial state must be finite, got {body!r}")
        self._t, self._n = 0.0, 0
        self._x, self._v = x, v
        self._f = np.zeros(self.ndof) if loads is None else self.generalised_force(loads)

    @property
    def acceleration(self) -> np.ndarray:
        """ẍ = M⁻¹(Q − C ẋ − f(x)) now, derived from the state."""
        return self._accel(self._x, self._v, self._f)

    def body_state(self) -> BodyState:
        """The motion now, as the aerofoil takes it.

        Returns
        -------
        BodyState
            α, α̇, h, ḣ and β, β̇ (0 without a flap).
        """
        x, v = self._x, self._v
        beta, beta_dot = (float(x[2]), float(v[2])) if self.ndof == 3 else (0.0, 0.0)
        return BodyState(alpha=float(x[1]), alpha_dot=float(v[1]), h=float(x[0]), h_dot=float(v[0]),
                         beta=beta, beta_dot=beta_dot)

    def description(self) -> dict:
        """Plain data that defines this section (stored in its state blobs).

        Returns
        -------
        dict
            Kind, parameters, ω_α, chord, u_ref, rho, springs and Newmark's (γ, β).
        """
        return {"kind": _KIND, "params": asdict(self.params), "omega_alpha": self.omega_alpha,
                "chord": self.chord, "u_ref": self.u_ref, "rho": self.rho,
                "springs": [asdict(s) for s in self.springs], "newmark": [self.gamma, self.beta]}

    def get_state(self) -> bytes:
        """(t, x, ẋ, Q) and the step count as bytes; equal states give equal bytes.

        Returns
        -------
        bytes
            A sealed state (:mod:`ldvm_cosim.aero.statefile`) holding also :meth:`description`.
        """
        return pack(self.description(), {"time": self._t, "step": self._n},
                    {"x": self._x, "v": self._v, "q": self._f})

    def set_state(self, blob: bytes) -> None:
        """Restore a state from :meth:`get_state`.

        Parameters
        ----------
        blob : bytes
            Bytes made by :meth:`get_state`.

        Raises
        ------
        ValueError
            If the state was made by a different section, or the bytes are not a valid state.
        """
        desc, s, arr = unpack(blob)
        if desc != json.loads(json.dumps(self.description(), sort_keys=True)):
            raise ValueError("TypicalSection.set_state: the state was made by a different section")
        self._t, self._n = float(s["time"]), int(s["step"])
        self._x, self._v, self._f = arr["x"].copy(), arr["v"].copy(), arr["q"].copy()

    # ------------------------------------------------------------------ forces
    def generalised_force(self, loads) -> np.ndarray:
        """Q = [lift, moment, hinge moment][:ndof] from a loads-like object or an array.

        Parameters
        ----------
        loads : loads-like or array_like
            A loads-like object has ``lift``, ``moment`` (and ``hinge_moment`` with a flap) attributes,
            dimensional with this section's c, U, ρ (an aerofoil ``Loads``); an array is taken as Q.

        Returns
        -------
        ndarray
            Q: lift up [force/span], moment about the pivot nose-up and hinge moment in the +β sense
            [force·length/span] (a new array).

        Raises
        ------
        ValueError
            If an array has not ``ndof`` components, or Q is not finite.
        """
        if hasattr(loads, "lift"):
            values = [loads.lift, loads.moment] + ([loads.hinge_moment] if self.ndof == 3 else [])
            q = np.array([float(v) for v in values])
        else:
            q = np.asarray(loads, dtype=float).reshape(-1)
            if q.size != self.ndof:
                raise ValueError(f"TypicalSection: a force vector needs {self.ndof} components, got {q.size}")
            q = q.copy()
        if not np.all(np.isfinite(q)):
            raise ValueError(f"TypicalSection: the aerodynamic loads are not finite: {q!r}")
        return q

    def _per_dof(self, x):
        """(K_ii, s_i, spring_i, x_i) for each DOF."""
        return zip(self._k_diag, self._unit, self.springs, x, strict=True)

    def restoring_force(self, x: np.ndarray) -> np.ndarray:
        """f(x): the springs' forces, f_i = K_ii s_i g_i(x_i/s_i).

        Parameters
        ----------
        x : ndarray
            Displacements [h, α(, β)].

        Returns
        -------
        ndarray
            [force/span, moments/span].
        """
        if self._linear:
            return self._k_diag * x
        return np.array([k * s * sp.force(xi / s) for k, s, sp, xi in self._per_dof(x)])

    def _restoring_tangent(self, x):
        """The diagonal of df/dx: K_ii g_i'(x_i/s_i)."""
        return np.array([k * sp.tangent(xi / s) for k, s, sp, xi in self._per_dof(x)])

    def _restoring_energy(self, x) -> float:
        """The strain energy Σ K_ii s_i² G_i(x_i/s_i) [energy/span]."""
        return float(sum(k * s * s * sp.energy(xi / s) for k, s, sp, xi in self._per_dof(x)))

    def _accel(self, x, v, q):
        """a = M⁻¹(Q − C ẋ − f(x))."""
        return self._minv @ (q - self.damping_matrix @ v - self.restoring_force(x))

    def energy(self) -> float:
        """Kinetic plus strain energy now [energy/span]."""
        return 0.5 * float(self._v @ self.mass_matrix @ self._v) + self._restoring_energy(self._x)

    # ------------------------------------------------------------------ the step
    def set_loads(self, loads) -> None:
        """Replace the generalised force acting now (the motion is unchanged).

        Parameters
        ----------
        loads : loads-like or array_like
            As for :meth:`generalised_force`.
        """
        self._f = self.generalised_force(loads)

    def step(self, loads, dt: float) -> BodyState:
        """Advance by ``dt`` with ``loads`` acting at the end of the step.

        Parameters
        ----------
        loads : loads-like or array_like
            The generalised force at t + dt (see :meth:`generalised_force`).
        dt : float
            The time step [time], finite and > 0.

        Returns
        -------
        BodyState
            The motion at t + dt.

        Raises
        ------
        ValueError
            For bad input, or when the motion is not finite.
        RuntimeError
            If Newton's method fails.

        Notes
        -----
        The state is only changed when the step succeeds (both errors leave the state as it was).
        """
        dt = self._step_size(dt)
        q1 = self.generalised_force(loads)
        x0, v0 = self._x, self._v
        x_hat, v_hat = self._predict(dt, self._accel(x0, v0, self._f))
        k_eff = self._effective(dt)
        rhs = q1 - self.damping_matrix @ v_hat
        if self._linear:
            # K_eff (x − x̂) + K x = rhs  →  (K_eff + K) x = rhs + K_eff x̂
            x1 = np.linalg.solve(k_eff + self.stiffness_matrix, rhs + k_eff @ x_hat)
            self.newton_iterations = 0
        else:
            x1 = self._newton(k_eff, x_hat, rhs, x0 + dt * v0)
        _, v1 = self._correct(dt, x1, x_hat, v_hat)
        if not (np.all(np.isfinite(x1)) and np.all(np.isfinite(v1))):
            raise ValueError(f"TypicalSection.step: the motion is not finite at t = {self._t + dt!r}")
        self._x, self._v, self._f = x1, v1, q1
        self._t += dt
        self._n += 1
        return self.body_state()

    def _newton(self, k_eff, x_hat, rhs, x_start):
        """Solve R(x) = K_eff (x − x̂) + f(x) − rhs = 0, R = ∇Φ, Φ strictly convex (κ ≥ 0).

        Newton's method with a backtracking line search on Φ or on the residual, from ``x_start``;
        ``RuntimeError`` after ``max_newton`` iterations without convergence.
        """

        def potential(x):
            d = x - x_hat
            return 0.5 * float(d @ k_eff @ d) + self._restoring_energy(x) - float(rhs @ x)

        def residual(x):
            return k_eff @ (x - x_hat) + self.restoring_force(x) - rhs

        scale = np.abs(rhs) + np.abs(k_eff @ x_hat) + self._k_diag * self._unit
        x, self.newton_iterations = solve_convex(
            residual, potential, lambda x: k_eff + np.diag(self._restoring_tangent(x)), x_start, scale, self._unit,
            self.newton_tol, self.max_newton, "TypicalSection.step")
        return x

    def __repr__(self) -> str:
        """U*, ω_α, t and x."""
        return (f"TypicalSection(U* = {self.speed_index:.6g}, omega_alpha = {self.omega_alpha:.6g}, "
                f"t = {self._t:.6g}, x = {self._x.tolist()})")


def check_aerofoil_matches(params: SectionParameters, config) -> None:
    """Check that the aerofoil ``config``'s pivot and hinge are the section's.

    Parameters
    ----------
    params : SectionParameters
        The section: pivot x_p/c = (1 + a)/2, hinge x_b/c = (1 + c)/2.
    config : SolverConfig
        The aerofoil's configuration (``pivot``, ``hinge`` as chord fractions).

    Raises
    ------
    ValueError
        If the pivot or the hinge differs by more than 1e-9 (chord fractions), or one has a flap and
        the other not; the message names the mismatch.
    """
    xp = params.pivot_fraction
    if abs(config.pivot - xp) > 1e-9:
        raise ValueError(f"aerofoil pivot = {config.pivot!r} (x_p/c) but the section's a = {params.a!r} "
                         f"puts it at {xp!r}")
    xb = params.hinge_fraction
    if (xb is None) != (config.hinge is None):
        raise ValueError(f"aerofoil hinge = {config.hinge!r} but the section {'has' if xb is not None else 'has no'} "
                         "flap")
    if xb is not None and abs(config.hinge - xb) > 1e-9:
        raise ValueError(f"aerofoil hinge = {config.hinge!r} (x_b/c) but the section's c = {params.c!r} "
                         f"puts it at {xb!r}")
