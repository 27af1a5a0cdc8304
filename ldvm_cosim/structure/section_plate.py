"""A typical section and a flexible plate as one structure: two-way inertial coupling in one Newmark step.

The displacements are x = [h, α(, β), q_1, …, q_N]: the rigid motion of a
:class:`~ldvm_cosim.structure.section.TypicalSection` (heave of the pivot up, pitch nose-up, flap
trailing-edge down) and the camber modes of a :class:`~ldvm_cosim.structure.plate.FlexiblePlate`
(η_def = c Σ q_j φ_j(x/c), up). A point of the chord at ξ = x/c moves up by

    w(ξ, t) = h − α c (ξ − ξ_p) − β c (ξ − ξ_b)₊ + c Σ_j q_j φ_j(ξ)          (small angles)

and the kinetic energy of the plate ½∫ m ẇ² dx couples the two sets through the plate's coupling
integrals S = ``plate.coupling`` (N × 3, the same S_h, S_α, S_β that force the modes in the one-way
model). Lagrange's equations of the whole structure are

    ⎡M_rr  Sᵀ  ⎤⎡ẍ_r⎤   ⎡C_r  0 ⎤⎡ẋ_r⎤   ⎡f_r(x_r)⎤   ⎡Q_r⎤
    ⎣S     M_qq⎦⎣q̈  ⎦ + ⎣0   C_q⎦⎣q̇  ⎦ + ⎣K_q q   ⎦ = ⎣Q_q⎦,

    S_h,j = c² ∫₀¹ m φ_j dξ,  S_α,j = −c³ ∫₀¹ m (ξ − ξ_p) φ_j dξ,  S_β,j = −c³ ∫_{ξ_b}^1 m (ξ − ξ_b) φ_j dξ,

with M_qq, C_q, K_q the plate's modal matrices, C_r and the restoring law f_r (linear K_r, or the
section's cubic/freeplay springs) the section's, Q_r = [lift, moment about the pivot, hinge moment]
and Q_q = ½ρU²c²·C_Qj (the aerofoil's ``Loads``). The one-way model
(:class:`~ldvm_cosim.structure.plate.SectionWithPlate`) keeps the lower row and drops Sᵀq̈ from the
upper one; this model keeps both, so the modes react on the section (a clamped leading edge is not a
fixed base) and the energy of the whole structure is conserved by the integrator.

**What the section's mass includes** (``plate_rigid_mass``). ``"included"`` (default): the section's
μ, x_α, r_α² (x_β, r_β²) describe the **whole** rigid section, the plate's rigid-body inertia
included, M_rr = M_section; the plate adds only the elastic coupling S and its modal M_qq, C_q, K_q.
This is the reading of the typical-section parameters of the flutter literature and of this
project's flutter tools (the measured inertia and uncoupled frequencies of the section as built),
it keeps ω_α = U/(bU*) the rigid section's pitch frequency, its rigid limit (EI → ∞, q → 0) is the
:class:`TypicalSection` with the same parameters, and with S = 0 it is ``SectionWithPlate`` exactly
(which also takes the section's M as the whole rigid mass). Physically the section must then be at
least as heavy as the plate it includes: M_section − M_plate,rigid (the plate's ∫ m of the rigid
shapes, :func:`plate_rigid_mass_matrix`) must be positive semi-definite, else ``ValueError``.
``"added"``: the section's parameters describe the rigid parts other than the plate, and
M_rr = M_section + M_plate,rigid (then ω_α is not the rigid system's pitch frequency).

**Time integration.** Newmark's method with the section's (γ, β) (average acceleration by default),
all DOFs in one implicit step: with linear springs one linear solve of (K_eff + K) x₁ = Q₁ − C v̂ +
K_eff x̂, K_eff = M/(βdt²) + γC/(βdt); with nonlinear springs Newton's method with the section's
line search (the residual is the gradient of a strictly convex potential: K_eff is positive
definite, the springs monotone). ``step(loads, dt)`` takes the loads at the **end** of the step and
returns the :class:`~ldvm_cosim.BodyState` at t + dt; ``set_loads`` replaces the force acting now.
The state (t, x, ẋ, Q, the energy accounts) is explicit; the acceleration is derived,
a = M⁻¹(Q − C ẋ − f(x)). ``get_state`` / ``set_state`` restore it bitwise.

The ``section`` and ``plate`` given to the constructor are **templates**: their matrices, springs,
load conversion and parameters are used, their own states are neither read nor advanced (ask this
object for the motion, the forces and the energy).

**Energy.** ``energy()`` = ½ ẋᵀM ẋ + Σ spring energies + ½ qᵀK_q q (whole structure, the cross term
q̇ᵀSẋ_r included). Over each step the aerodynamic work ½(Q_n + Q_{n+1})·Δx and the dissipation
½(C v_n + C v_{n+1})·Δx are booked; with average acceleration and linear springs
W_aero = ΔE + D holds to round-off for the forces the integrator used (with cubic or freeplay
springs the residual also holds the trapezoidal rule's error on the spring work). ``set_loads``
re-books the last step's work with the replaced force, so in a coupled run the residual measures
the energy that the coupling creates or destroys. ``work_inertial`` is a diagnostic, not part of the
balance: the work of the rigid motion's inertia on the modes, ½(−S ẍ_r,n − S ẍ_r,n+1)·Δq, the
counterpart of the one-way plate's ``work_inertial`` (internal here: it is what the section gives
the modes, and the cross kinetic term returns it).
"""

from __future__ import annotations

import json

import numpy as np

from ..aero.state import BodyState
from ..aero.statefile import pack, unpack
from .plate import FlexiblePlate, SectionWithPlate, _evaluate
from .newmark_state import NewmarkState
from .newton import solve_convex
from .section import TypicalSection

__all__ = ["CoupledSectionPlate", "plate_rigid_mass_matrix", "section_plate", "PLATE_RIGID_MASS", "MODELS"]

_KIND = "coupled_section_plate"
#: What the section's mass includes: the plate's rigid-body inertia ("included") or not ("added").
PLATE_RIGID_MASS = ("included", "added")
#: The models of a section carrying a plate, by name (:func:`section_plate`).
MODELS = ("two_way", "one_way")
_NAMES = ("h", "alpha", "beta")


def plate_rigid_mass_matrix(plate: FlexiblePlate, ndof: int = 3) -> np.ndarray:
    """The plate's mass matrix in the rigid motion: ∫ m r_a r_b dx, r = (1, −c(ξ − ξ_p), −c(ξ − ξ_b)₊).

    Parameters
    ----------
    plate : FlexiblePlate
        The plate (its mass distribution, chord, pivot and hinge; its quadrature).
    ndof : int, optional
        2 (h, α) or 3 (h, α, β; the β row is zero without a hinge).

    Returns
    -------
    ndarray, (ndof, ndof)
        [[c∫m, −c²∫m(ξ − ξ_p), …], …] for x = [h, α(, β)], h up [kg/m, kg·m/m, kg·m²/m].
    """
    c = plate.chord
    xi, w = plate.quadrature()
    m = _evaluate(plate._mass_dist, xi)
    shapes = [np.ones_like(xi), -c * (xi - plate.pivot)]
    if ndof == 3:
        shapes.append(-c * np.where(xi > plate.hinge, xi - plate.hinge, 0.0) if plate.hinge is not None
                      else np.zeros_like(xi))
    r = np.array(shapes)
    mm = c * (r * (w * m)) @ r.T
    return 0.5 * (mm + mm.T)


class CoupledSectionPlate(NewmarkState):
    """A typical section carrying a flexible plate, inertially coupled both ways (module docstring).

    The interface is :class:`~ldvm_cosim.structure.plate.SectionWithPlate`'s (that of the masters of
    :mod:`ldvm_cosim.coupling`): ``reset``, ``set_loads``, ``step(loads, dt) -> BodyState``,
    ``body_state``, ``force``, ``generalised_force``, ``get_state`` / ``set_state``, ``time``,
    ``load_scale``, ``semichord``, plus ``energy`` and ``energy_balance``.

    Parameters
    ----------
    section : TypicalSection
        The rigid motion's parameters: mass, damping and stiffness matrices, springs, Newmark's (γ, β),
        Newton's tolerance; its state is not used.
    plate : FlexiblePlate
        The modes (no prescribed motion; the section's chord, u_ref, rho, pivot, hinge and Newmark
        parameters); its state is not used.
    plate_rigid_mass : str, optional
        ``"included"`` (default): the section's mass matrix is the whole rigid section's, the plate's
        rigid-body inertia included; ``"added"``: the plate's is added to it (module docstring).
    initial : BodyState, optional
        The state at t = 0 (h, α, β, rates, q, q̇); default rest.

    Attributes
    ----------
    mass_matrix, damping_matrix, stiffness_matrix : ndarray
        The assembled M, C and K (K: the linear stiffness of the springs) for x = [h, α(, β), q].
    coupling : ndarray, (N, ndof)
        S: the plate's coupling integrals over the section's rigid DOFs.
    ndof, n_modes : int
        The section's rigid DOFs (2 or 3) and the plate's modes N.
    load_scale : ndarray
        [the section's, the plate's]: Q / load_scale are Cl, Cm(, Ch), C_Q1 … C_QN.
    newton_iterations : int
        Newton iterations of the last step (0: a linear solve).

    Raises
    ------
    ValueError
        Naming the parameter and its value: a section that is not a TypicalSection, a plate that is not
        a FlexiblePlate or has a prescribed motion, a chord, u_ref, rho, pivot, hinge or Newmark (γ, β)
        that differ, an unknown ``plate_rigid_mass``, a section lighter than the plate it includes, or
        an assembled mass matrix that is not positive definite.
    """

    def __init__(self, section: TypicalSection, plate: FlexiblePlate, plate_rigid_mass: str = "included",
                 initial: BodyState | None = None):
        if not isinstance(section, TypicalSection):
            raise ValueError(f"CoupledSectionPlate: section must be a TypicalSection, got {type(section).__name__}")
        if not isinstance(plate, FlexiblePlate):
            raise ValueError(f"CoupledSectionPlate: plate must be a FlexiblePlate, got {type(plate).__name__}")
        if plate.motion is not None:
            raise ValueError("CoupledSectionPlate: the plate must not have a prescribed motion (the section moves it)")
        if plate_rigid_mass not in PLATE_RIGID_MASS:
            raise ValueError(f"CoupledSectionPlate: plate_rigid_mass = {plate_rigid_mass!r}: must be one of "
                             f"{list(PLATE_RIGID_MASS)}")
        for name in ("chord", "u_ref", "rho"):
            a, b = getattr(section, name), getattr(plate, name)
            if abs(a - b) > 1e-12 * b:
                raise ValueError(f"CoupledSectionPlate: section {name} = {a!r} but plate {name} = {b!r}")
        params = section.params
        if abs(plate.pivot - params.pivot_fraction) > 1e-9:
            raise ValueError(f"CoupledSectionPlate: plate pivot = {plate.pivot!r} (x_p/c) but the section's "
                             f"a = {params.a!r} puts it at {params.pivot_fraction!r}")
        xb = params.hinge_fraction
        if (xb is None) != (plate.hinge is None) or (xb is not None and abs(plate.hinge - xb) > 1e-9):
            raise ValueError(f"CoupledSectionPlate: plate hinge = {plate.hinge!r} but the section's flap "
                             f"hinge is {xb!r} (x_b/c)")
        if (section.gamma, section.beta) != (plate.gamma, plate.beta):
            raise ValueError(f"CoupledSectionPlate: section newmark = {(section.gamma, section.beta)!r} but plate "
                             f"newmark = {(plate.gamma, plate.beta)!r}: one step needs one scheme")
        self.section, self.plate = section, plate
        self.plate_rigid_mass = plate_rigid_mass
        nr, n = section.ndof, plate.n_modes
        self.ndof, self.n_modes = nr, n
        self.chord, self.u_ref, self.rho = section.chord, section.u_ref, section.rho
        self.semichord = section.semichord
        self.gamma, self.beta = section.gamma, section.beta
        self.coupling = plate.coupling[:, :nr].copy()
        m_plate = plate_rigid_mass_matrix(plate, nr)
        m_rr = section.mass_matrix.copy()
        if plate_rigid_mass == "included":
            rest = np.linalg.eigvalsh(m_rr - m_plate)
            if rest[0] < -1e-12 * float(np.max(np.abs(m_rr))):
                names = ("mu", "x_alpha", "r_alpha2") + (("x_beta", "r_beta2") if nr == 3 else ())
                given = ", ".join(f"{k} = {getattr(params, k)!r}" for k in names)
                raise ValueError(
                    f"CoupledSectionPlate: plate_rigid_mass = 'included' but the section ({given}) does not "
                    f"carry the plate it includes: M_section - M_plate,rigid has the eigenvalue "
                    f"{float(rest[0])!r} < 0 (mass per span: section {float(m_rr[0, 0])!r}, plate "
                    f"{float(m_plate[0, 0])!r}; M_plate,rigid = {np.round(m_plate, 6).tolist()!r}); "
                    "make the section heavier or use plate_rigid_mass = 'added'")
        else:
            m_rr = m_rr + m_plate
        mm = np.zeros((nr + n, nr + n))
        mm[:nr, :nr], mm[nr:, nr:] = m_rr, plate.mass_matrix
        mm[nr:, :nr], mm[:nr, nr:] = self.coupling, self.coupling.T
        d = 1.0 / np.sqrt(np.diag(mm))
        lowest = float(np.linalg.eigvalsh(mm * np.outer(d, d))[0])   # scale-free: M with a unit diagonal
        if not lowest > 1e-12:
            raise ValueError(f"CoupledSectionPlate: the assembled mass matrix is not positive definite (lowest "
                             f"eigenvalue {lowest!r} of M with a unit diagonal): a mode shape of "
                             f"{[m.as_dict() for m in plate.modes]!r} is a rigid motion that the section's "
                             "remaining mass does not carry")
        cc = np.zeros_like(mm)
        cc[:nr, :nr], cc[nr:, nr:] = section.damping_matrix, plate.damping_matrix
        kk = np.zeros_like(mm)
        kk[:nr, :nr], kk[nr:, nr:] = section.stiffness_matrix, plate.stiffness_matrix
        self.mass_matrix, self.damping_matrix, self.stiffness_matrix = mm, cc, kk
        self._minv = np.linalg.inv(mm)
        self._linear = section._linear
        self.load_scale = np.concatenate([np.asarray(section.load_scale, dtype=float), plate.load_scale])
        self.newton_iterations = 0
        self._eff_cache = None
        self.reset(initial)

    # ------------------------------------------------------------------ description
    def description(self) -> dict:
        """Plain data that defines this structure (stored in its state blobs)."""
        return {"kind": _KIND, "section": self.section.description(), "plate": self.plate.description(),
                "plate_rigid_mass": self.plate_rigid_mass}

    def natural_frequencies(self) -> np.ndarray:
        """In-vacuo natural frequencies √eig(K, M) of the assembled matrices [rad/time], ascending.

        K is the springs' linear stiffness (the tangent at zero is not used: a freeplay's is zero).
        """
        from scipy.linalg import eigh

        w2 = eigh(self.stiffness_matrix, self.mass_matrix, eigvals_only=True)
        return np.sqrt(np.clip(w2, 0.0, None))

    # ------------------------------------------------------------------ state
    def reset(self, initial: BodyState | None = None, loads=None) -> None:
        """Back to t = 0 at ``initial`` (default rest), with the force ``loads`` acting (default 0).

        Parameters
        ----------
        initial : BodyState, optional
            h, α, β, their rates and q, q̇ (empty q: zeros); β and β̇ must be 0 without a flap.
        loads : loads-like or array_like, optional
            The force at t = 0 (see :meth:`generalised_force`).

        Raises
        ------
        ValueError
            If ``initial`` is not a BodyState, is not finite, has the wrong number of modes or moves a
            flap the section lacks, or ``loads`` is bad; the state is then unchanged.
        """
        body = initial if initial is not None else BodyState()
        if not isinstance(body, BodyState):
            raise ValueError(f"CoupledSectionPlate.reset: initial must be a BodyState, got {type(body).__name__}")
        nr, n = self.ndof, self.n_modes
        if nr == 2 and (body.beta != 0.0 or body.beta_dot != 0.0):
            raise ValueError(f"CoupledSectionPlate.reset: this section has no flap; beta = {body.beta!r} and "
                             f"beta_dot = {body.beta_dot!r} must be 0")
        q = np.array(body.q, dtype=float) if body.q else np.zeros(n)
        qd = np.array(body.q_dot, dtype=float) if body.q_dot else np.zeros(n)
        if q.size != n or qd.size != n:
            raise ValueError(f"CoupledSectionPlate.reset: initial q and q_dot need {n} entries "
                             f"(got {q.size}, {qd.size})")
        x = np.concatenate([[body.h, body.alpha, body.beta][:nr], q])
        v = np.concatenate([[body.h_dot, body.alpha_dot, body.beta_dot][:nr], qd])
        if not (np.all(np.isfinite(x)) and np.all(np.isfinite(v))):
            raise ValueError(f"CoupledSectionPlate.reset: the initial state must be finite, got {body!r}")
        f = np.zeros(nr + n) if loads is None else self.generalised_force(loads)
        self._t, self._n = 0.0, 0
        self._x, self._v, self._f = x, v, f
        self._dx = np.zeros(nr + n)
        self._acc = {"work_aero_rigid": 0.0, "work_aero_modal": 0.0, "work_inertial": 0.0, "dissipated": 0.0,
                     "energy0": 0.0}
        self._acc["energy0"] = self.energy()

    @property
    def acceleration(self) -> np.ndarray:
        """ẍ = M⁻¹(Q − C ẋ − f(x)) now, derived from the state."""
        return self._accel(self._x, self._v, self._f)

    def body_state(self) -> BodyState:
        """The motion now: h, α, β (0 without a flap), their rates and q, q̇."""
        x, v, nr = self._x, self._v, self.ndof
        beta, beta_dot = (float(x[2]), float(v[2])) if nr == 3 else (0.0, 0.0)
        return BodyState(alpha=float(x[1]), alpha_dot=float(v[1]), h=float(x[0]), h_dot=float(v[0]),
                         beta=beta, beta_dot=beta_dot, q=tuple(float(y) for y in x[nr:]),
                         q_dot=tuple(float(y) for y in v[nr:]))

    def get_state(self) -> bytes:
        """(t, x, ẋ, Q, the energy accounts) and the step count as bytes; equal states give equal bytes."""
        return pack(self.description(), {"time": self._t, "step": self._n, **self._acc},
                    {"x": self._x, "v": self._v, "f": self._f, "dx": self._dx})

    def set_state(self, blob: bytes) -> None:
        """Restore a state of :meth:`get_state`.

        Raises
        ------
        ValueError
            If the bytes are not a state, or the state was made by a different structure (the state is
            then unchanged).
        """
        desc, s, arr = unpack(blob)
        if desc != json.loads(json.dumps(self.description(), sort_keys=True)):
            raise ValueError("CoupledSectionPlate.set_state: the state was made by a different structure")
        size = self.ndof + self.n_modes
        if any(arr.get(k) is None or arr[k].size != size for k in ("x", "v", "f", "dx")):
            raise ValueError(f"CoupledSectionPlate.set_state: the state's arrays are not of {size} entries")
        acc = {k: float(s[k]) for k in ("work_aero_rigid", "work_aero_modal", "work_inertial", "dissipated",
                                         "energy0")}
        self._t, self._n = float(s["time"]), int(s["step"])
        self._acc = acc
        self._x, self._v, self._f, self._dx = (arr[k].copy() for k in ("x", "v", "f", "dx"))

    # ------------------------------------------------------------------ forces
    def generalised_force(self, loads) -> np.ndarray:
        """[lift, moment, (hinge moment), Q_aero,1 … Q_aero,N] of ``loads``.

        Parameters
        ----------
        loads : loads-like or array_like
            An aerofoil ``Loads`` (``lift``, ``moment``, ``hinge_moment``, ``q_force``), or an array of
            ndof + N forces.

        Returns
        -------
        ndarray
            The generalised force (a new array).

        Raises
        ------
        ValueError
            For the wrong number of entries or values that are not finite.
        """
        if hasattr(loads, "lift"):
            return np.concatenate([self.section.generalised_force(loads), self.plate.generalised_force(loads)])
        size = self.ndof + self.n_modes
        try:
            f = np.array(loads, dtype=float).reshape(-1)
        except (TypeError, ValueError):
            raise ValueError(f"CoupledSectionPlate: loads = {loads!r}: not loads-like or a force vector") from None
        if f.size != size:
            raise ValueError(f"CoupledSectionPlate: a force vector needs {size} components, got {f.size}")
        if not np.all(np.isfinite(f)):
            raise ValueError(f"CoupledSectionPlate: the aerodynamic loads are not finite: {f!r}")
        return f

    def restoring_force(self, x) -> np.ndarray:
        """f(x) = [the section's springs f_r(x_r), K_q q]."""
        nr = self.ndof
        return np.concatenate([self.section.restoring_force(x[:nr]), self.plate.stiffness_matrix @ x[nr:]])

    def _accel(self, x, v, f):
        return self._minv @ (f - self.damping_matrix @ v - self.restoring_force(x))

    def set_loads(self, loads) -> None:
        """Replace the force acting now; the last step's works are re-booked with it."""
        f = self.generalised_force(loads)
        nr, dx = self.ndof, self._dx
        df = f - self._f
        da = self._minv @ df                           # the end-of-step acceleration changes with the force
        acc = self._acc
        acc["work_aero_rigid"] += 0.5 * float(df[:nr] @ dx[:nr])
        acc["work_aero_modal"] += 0.5 * float(df[nr:] @ dx[nr:])
        acc["work_inertial"] -= 0.5 * float((self.coupling @ da[:nr]) @ dx[nr:])
        self._f = f

    # ------------------------------------------------------------------ energy
    def energy(self) -> float:
        """½ ẋᵀM ẋ + the springs' energy + ½ qᵀK_q q now (the whole structure) [J/m]."""
        nr, x, v = self.ndof, self._x, self._v
        q = x[nr:]
        return (0.5 * float(v @ self.mass_matrix @ v) + self.section._restoring_energy(x[:nr])
                + 0.5 * float(q @ self.plate.stiffness_matrix @ q))

    def energy_balance(self) -> dict:
        """The energy accounts since t = 0 [J/m].

        Returns
        -------
        dict
            ``energy`` (now), ``delta_energy``, ``work_aero`` (= ``work_aero_rigid`` + ``work_aero_modal``),
            ``dissipated`` (≥ 0), ``residual`` = work_aero − delta_energy − dissipated, and ``work_inertial``
            (a diagnostic outside the balance: the rigid motion's inertial work on the modes).
        """
        e = self.energy()
        a = self._acc
        w = a["work_aero_rigid"] + a["work_aero_modal"]
        de = e - a["energy0"]
        return {"energy": e, "delta_energy": de, "work_aero": w, "work_aero_rigid": a["work_aero_rigid"],
                "work_aero_modal": a["work_aero_modal"], "work_inertial": a["work_inertial"],
                "dissipated": a["dissipated"], "residual": w - de - a["dissipated"]}

    # ------------------------------------------------------------------ the step
    def step(self, loads, dt: float) -> BodyState:
        """Advance all DOFs by ``dt`` in one Newmark step, with ``loads`` acting at the end of the step.

        Parameters
        ----------
        loads : loads-like or array_like
            The force at t + dt (see :meth:`generalised_force`).
        dt : float
            The step, finite and > 0.

        Returns
        -------
        BodyState
            The motion at t + dt.

        Raises
        ------
        ValueError
            For bad input (naming it) or a motion that is not finite.
        RuntimeError
            If Newton's method fails (nonlinear springs).

        Notes
        -----
        The state is only changed when the step succeeds.
        """
        dt = self._step_size(dt)
        f1 = self.generalised_force(loads)
        x0, v0, f0 = self._x, self._v, self._f
        a0 = self._accel(x0, v0, f0)
        x_hat, v_hat = self._predict(dt, a0)
        k_eff = self._effective(dt)
        c = self.damping_matrix
        rhs = f1 - c @ v_hat
        if self._linear:
            x1 = np.linalg.solve(k_eff + self.stiffness_matrix, rhs + k_eff @ x_hat)
            iterations = 0
        else:
            x1, iterations = self._newton(k_eff, x_hat, rhs, x0 + dt * v0)
        a1, v1 = self._correct(dt, x1, x_hat, v_hat)
        if not (np.all(np.isfinite(x1)) and np.all(np.isfinite(v1))):
            raise ValueError(f"CoupledSectionPlate.step: the motion is not finite at t = {self._t + dt!r}")
        nr = self.ndof
        dx = x1 - x0
        acc = dict(self._acc)
        acc["work_aero_rigid"] += 0.5 * float((f0[:nr] + f1[:nr]) @ dx[:nr])
        acc["work_aero_modal"] += 0.5 * float((f0[nr:] + f1[nr:]) @ dx[nr:])
        acc["work_inertial"] -= 0.5 * float((self.coupling @ (a0[:nr] + a1[:nr])) @ dx[nr:])
        acc["dissipated"] += 0.5 * float((c @ v0 + c @ v1) @ dx)
        self._x, self._v, self._f, self._dx, self._acc = x1, v1, f1, dx, acc
        self._t += dt
        self._n += 1
        self.newton_iterations = iterations
        return self.body_state()

    def _newton(self, k_eff, x_hat, rhs, x_start):
        """Solve R(x) = K_eff (x − x̂) + f(x) − rhs = 0 (R = ∇Φ, Φ strictly convex), as the section does.

        Returns (x, iterations); ``RuntimeError`` after the section's ``max_newton`` iterations.
        """
        sec, nr = self.section, self.ndof
        k_q = self.plate.stiffness_matrix

        def potential(x):
            d = x - x_hat
            q = x[nr:]
            return (0.5 * float(d @ k_eff @ d) + sec._restoring_energy(x[:nr]) + 0.5 * float(q @ k_q @ q)
                    - float(rhs @ x))

        def residual(x):
            return k_eff @ (x - x_hat) + self.restoring_force(x) - rhs

        unit = np.concatenate([sec._unit, np.ones(self.n_modes)])
        scale = np.abs(rhs) + np.abs(k_eff @ x_hat) + np.concatenate([sec._k_diag * sec._unit, np.abs(np.diag(k_q))])

        def jacobian(x):
            jac = k_eff.copy()
            jac[:nr, :nr] += np.diag(sec._restoring_tangent(x[:nr]))
            jac[nr:, nr:] += k_q
            return jac

        return solve_convex(residual, potential, jacobian, x_start, scale, unit, sec.newton_tol, sec.max_newton,
                            "CoupledSectionPlate.step")

    def __repr__(self) -> str:
        return (f"CoupledSectionPlate(ndof = {self.ndof}, n_modes = {self.n_modes}, plate_rigid_mass = "
                f"{self.plate_rigid_mass!r}, t = {self._t:.6g}, x = {self._x.tolist()})")


def section_plate(section: TypicalSection, plate: FlexiblePlate, model: str = "two_way", **kwargs):
    """A section carrying a plate, by model name: the two-way model (default) or the one-way one.

    Parameters
    ----------
    section, plate
        As for :class:`CoupledSectionPlate`.
    model : str, optional
        ``"two_way"`` (default, :class:`CoupledSectionPlate`: one mass matrix, the modes react on the
        section, the physically consistent model) or ``"one_way"``
        (:class:`~ldvm_cosim.structure.plate.SectionWithPlate`: base excitation only, for comparison).
    **kwargs
        Further arguments of :class:`CoupledSectionPlate` (``plate_rigid_mass``, ``initial``); none
        for the one-way model.

    Returns
    -------
    CoupledSectionPlate or SectionWithPlate

    Raises
    ------
    ValueError
        For an unknown ``model``, or arguments the one-way model does not take.
    """
    if model == "two_way":
        return CoupledSectionPlate(section, plate, **kwargs)
    if model == "one_way":
        if kwargs:
            raise ValueError(f"section_plate: model = 'one_way' takes no {sorted(kwargs)} (its section's mass "
                             "is the whole rigid section's, as plate_rigid_mass = 'included')")
        return SectionWithPlate(section, plate)
    raise ValueError(f"section_plate: model = {model!r}: must be one of {list(MODELS)}")
