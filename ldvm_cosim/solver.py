"""The aerofoil solver: LDVM with a trailing-edge flap behind one step call.

``AeroSolver(config)`` holds the whole state explicitly (time, pivot position, last body state, the
free vortices, the recent Fourier coefficients, counters); ``step(body, dt)`` advances it and returns
the loads. The contract of ``step`` (numbered, as the rest of the package relies on it):

1. ``body`` is the body's kinematic state (α, α̇, h, ḣ, β, β̇, optional forward speed) at the **end**
   of the step, time ``solver.time + dt`` (the staggered-coupling convention: the structure predicts,
   the aerofoil answers with the loads at t + dt).
2. If ``dt`` exceeds the configured ``config.dt``, the step is split into n = ⌈dt / config.dt⌉ equal
   sub-steps; the kinematics between the previous state and ``body`` follow cubic Hermite
   interpolation of values and rates. Loads are returned for the end of the last sub-step.
3. Bad input (a non-finite field, dt ≤ 0 or non-finite, |α| > ``alpha_limit``, |β| > ``beta_limit``,
   also at an interpolated sub-step, or more than ``MAX_SUBSTEPS`` sub-steps) raises ``ValueError``
   naming the field and value. A failure of any kind leaves the solver's state exactly as it was.
4. Within a sub-step (SPEC §3): place the new TEV; solve Kelvin's theorem directly for its strength
   (1×1); if |A_0| then exceeds LESP_crit, place an LEV and solve Kelvin and A_0 = ±LESP_crit together
   (2×2); compute the loads; convect every free vortex with the velocity of the free vortices and the
   bound sheet.
5. ``get_state()`` returns the whole state as bytes; ``set_state(blob)`` restores it; continuing from a
   restored state is bitwise identical to never having stopped.

Before the first step the body is taken to have moved at the first state's rates (so a first step
longer than ``config.dt`` interpolates linearly), unless ``reset(initial_state)`` gave the state at
time 0.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np

from .camber import camber_from_spec
from .chord import ChordGrid
from .config import SolverConfig
from .deformation import Flap, Rigid
from .fastsum import fmm_self_induced_velocity
from .kernels import induced_velocity
from .penetration import PlatePose, keep_sides
from .kinematics import extrapolated_start, hermite_states, to_body, to_inertial
from .lesp import bound_circulation, solve_tev, solve_tev_lev
from .loads import closed_form_loads, pressure_loads
from .state import BodyState, Loads
from .statefile import pack, unpack
from .wake import LEV, TEV, Wake
from .wake_management import fade_weights, manage_wake

__all__ = ["AeroSolver", "MAX_SUBSTEPS"]

MAX_SUBSTEPS = 1_000_000


@dataclass(frozen=True)
class _State:
    """Everything that evolves. Immutable: a step builds a new one and commits it at the end."""

    time: float
    step: int
    x_pivot: float               # inertial X of the pivot [length]
    body: BodyState | None       # body state at ``time`` (None before the first step / reset)
    dt_prev: float               # size of the last sub-step (0 before the first)
    dt_prev2: float              # size of the one before
    n_hist: int                  # how many past Fourier vectors are valid (0, 1, 2)
    a_now: np.ndarray            # A_n at ``time`` (as solved)
    a_prev: np.ndarray           # A_n at ``time`` for the rates (shifted by wake-management changes)
    a_prev2: np.ndarray          # the same one sub-step earlier
    gamma_le: float              # Γ_LE: total circulation shed through the leading edge
    gamma_le_prev: float
    gamma_le_prev2: float
    gamma_removed: float         # circulation of vortices removed by wake management
    lev_active: bool             # an LEV was shed in the last sub-step
    wake: Wake


def _backward_rate(f1, f0, fm1, h2, h1, n_hist, order):
    """df/dt at the newest point from values at t, t − h2, t − h2 − h1 (BDF1/BDF2, variable step)."""
    if n_hist == 0:
        return np.zeros_like(f1) if isinstance(f1, np.ndarray) else 0.0
    if n_hist == 1 or order == 1:
        return (f1 - f0) / h2
    c1 = (2.0 * h2 + h1) / (h2 * (h2 + h1))
    c0 = -(h2 + h1) / (h2 * h1)
    cm1 = h2 / (h1 * (h2 + h1))
    return c1 * f1 + c0 * f0 + cm1 * fm1


class AeroSolver:
    """LDVM aerofoil with optional flap and LEV shedding behind ``step`` (see the module docstring).

    Attributes: ``config`` (the :class:`SolverConfig`), ``time``, ``step_count``, ``wake`` (the free
    vortices, inertial frame), ``last_body`` (the body state at ``time`` or None).
    """

    def __init__(self, config: SolverConfig | None = None, **kwargs):
        if config is None:
            config = SolverConfig(**kwargs)
        elif kwargs:
            config = config.replace(**kwargs)
        if not isinstance(config, SolverConfig):
            raise ValueError(f"AeroSolver: config must be a SolverConfig, got {type(config).__name__}")
        self.config = config
        scheme = config.scheme
        self.camber = camber_from_spec(config.foil)
        self.deformation = Flap(config.hinge) if config.hinge is not None else Rigid()
        breaks = tuple(self.deformation.breaks) + tuple(self.camber.breaks)
        self.grid = ChordGrid(config.n_nodes, config.n_fourier, breaks, split=scheme.split_at_hinge)
        c = config.chord
        g = self.grid
        # geometry that does not change in time
        self._x_rel_nodes = c * g.xc - c * config.pivot
        self._x_rel_q = c * g.xc_q - c * config.pivot
        self._x_rel_panel = c * g.xc_panel - c * config.pivot
        self._eta_af_nodes = c * self.camber.eta(g.xc)
        self._eta_af_q = c * self.camber.eta(g.xc_q)
        self._eta_af_panel = c * self.camber.eta(g.xc_panel)
        self._slope_af_q = self.camber.slope(g.xc_q)
        self._weight_q = self.deformation.force_weight(g.xc_q)
        self._core4 = (config.core_radius * c) ** 4
        self._panel_core4 = np.full(config.n_nodes - 1, self._core4)
        self._closed_form = (not scheme.pressure_loads) and self.camber.is_flat and config.hinge is None
        self.reset()

    # ------------------------------------------------------------------ public state access
    def reset(self, initial: BodyState | None = None) -> None:
        """Back to time 0 with no wake; ``initial`` (optional) is the body state at time 0."""
        if initial is not None:
            initial.validate(self.config.alpha_limit, self.config.beta_limit)
        m = self.config.n_fourier + 1
        self._st = _State(0.0, 0, 0.0, initial, 0.0, 0.0, 0, np.zeros(m), np.zeros(m), np.zeros(m),
                          0.0, 0.0, 0.0, 0.0, False, Wake.empty())

    @property
    def time(self) -> float:
        return self._st.time

    @property
    def step_count(self) -> int:
        return self._st.step

    @property
    def wake(self) -> Wake:
        return self._st.wake

    @property
    def last_body(self) -> BodyState | None:
        return self._st.body

    @property
    def fourier(self) -> np.ndarray:
        """A_0…A_M at the current time (a copy)."""
        return self._st.a_now.copy()

    @property
    def gamma_removed(self) -> float:
        return self._st.gamma_removed

    def bound_circulation(self) -> float:
        return bound_circulation(self._st.a_now, self.config.chord, self.config.u_ref)

    def kelvin_residual(self) -> float:
        """Γ_b + Σ Γ_free + Γ_removed (zero to round-off after every step)."""
        st = self._st
        if st.step == 0:
            return 0.0
        return self.bound_circulation() + st.wake.total_circulation() + st.gamma_removed

    def camber_line(self) -> tuple[np.ndarray, np.ndarray]:
        """Inertial (X, Z) of the deformed camber line at the chord nodes, LE first."""
        st = self._st
        body = st.body or BodyState()
        eta = self._eta_af_nodes + self.config.chord * self.deformation.shape(self.grid.xc, body)[0]
        return to_inertial(self._x_rel_nodes, eta, body.alpha, st.x_pivot, body.h)

    def hinge_point(self) -> tuple[float, float] | None:
        if self.config.hinge is None:
            return None
        st = self._st
        body = st.body or BodyState()
        c = self.config.chord
        xb = c * self.config.hinge
        x, z = to_inertial(xb - c * self.config.pivot, c * float(self.camber.eta(self.config.hinge)),
                           body.alpha, st.x_pivot, body.h)
        return float(x), float(z)

    def get_state(self) -> bytes:
        """The whole state as bytes (see :mod:`ldvm_cosim.statefile`)."""
        st = self._st
        b = st.body
        body = [math.nan] * 7 if b is None else [b.alpha, b.alpha_dot, b.h, b.h_dot, b.beta, b.beta_dot,
                                                 math.nan if b.u is None else b.u]
        scalars = {"time": st.time, "step": st.step, "x_pivot": st.x_pivot, "has_body": b is not None,
                   "dt_prev": st.dt_prev, "dt_prev2": st.dt_prev2, "n_hist": st.n_hist,
                   "gamma_le": st.gamma_le, "gamma_le_prev": st.gamma_le_prev, "gamma_le_prev2": st.gamma_le_prev2,
                   "gamma_removed": st.gamma_removed, "lev_active": st.lev_active}
        arrays = {"body": np.array(body), "a_now": st.a_now, "a_prev": st.a_prev, "a_prev2": st.a_prev2,
                  **{f"wake_{k}": v for k, v in st.wake.arrays().items()}}
        return pack(self.config.as_dict(), scalars, arrays)

    def set_state(self, blob: bytes) -> None:
        """Restore a state from ``get_state``; refuses one made with another configuration."""
        cfg, s, arr = unpack(blob)
        if cfg != _jsonable(self.config.as_dict()):
            raise ValueError("set_state: the state was made by a solver with a different configuration")
        body = None
        if s["has_body"]:
            v = arr["body"]
            body = BodyState(*(float(x) for x in v[:6]), u=None if math.isnan(v[6]) else float(v[6]))
        wake = Wake.from_arrays({k[5:]: v for k, v in arr.items() if k.startswith("wake_")})
        self._st = _State(float(s["time"]), int(s["step"]), float(s["x_pivot"]), body, float(s["dt_prev"]),
                          float(s["dt_prev2"]), int(s["n_hist"]), arr["a_now"], arr["a_prev"], arr["a_prev2"],
                          float(s["gamma_le"]), float(s["gamma_le_prev"]), float(s["gamma_le_prev2"]),
                          float(s["gamma_removed"]), bool(s["lev_active"]), wake)

    def _kinematic_downwash(self, body: BodyState, u_fwd: float):
        """Camber η, slope ∂η/∂x and the motion's part of W at the quadrature points (SPEC §3):
        W_kin = −U sin α + ḣ cos α − α̇ (x − x_p) + ∂η/∂t + ∂η/∂x (U cos α + ḣ sin α − α̇ η)."""
        c, g = self.config.chord, self.grid
        ca, sa = math.cos(body.alpha), math.sin(body.alpha)
        eta_d, slope_d, rate_d = self.deformation.shape(g.xc_q, body)
        eta = self._eta_af_q + c * eta_d
        eta_x = self._slope_af_q + slope_d
        w_kin = (-u_fwd * sa + body.h_dot * ca - body.alpha_dot * self._x_rel_q + c * rate_d
                 + eta_x * (u_fwd * ca + body.h_dot * sa - body.alpha_dot * eta))
        return eta, eta_x, w_kin

    def _plate_core4_of(self, x, z, kind, x_te, z_te) -> np.ndarray:
        """r_c⁴ of each free vortex for its velocity on the plate (see ``Scheme.plate_core_*``)."""
        sch, c = self.config.scheme, self.config.chord
        if sch.plate_core_tev_ratio > 0.0:
            d = np.hypot(x - x_te, z - z_te)
            rc_tev = np.maximum(sch.plate_core_tev * c, np.minimum(sch.plate_core_tev_max * c, sch.plate_core_tev_ratio * d))
            c4_tev = rc_tev**4
        else:
            c4_tev = (sch.plate_core_tev * c) ** 4
        return np.where(kind == LEV, (sch.plate_core_lev * c) ** 4, c4_tev)

    def _inducing(self, wake: Wake, x_te: float) -> np.ndarray:
        """The circulation each free vortex induces with (faded beyond ``wake.remove_beyond``)."""
        w = fade_weights(wake, x_te, self.config.wake, self.config.chord)
        return wake.gamma if w is None else wake.gamma * w

    def _wake_fourier(self, wake: Wake, xn, zn, alpha, etax_q) -> np.ndarray:
        """The free vortices' part of A_0…A_M for the plate at nodes (xn, zn)."""
        g = self.grid
        c4 = self._plate_core4_of(wake.x, wake.z, wake.kind, xn[-1], zn[-1])
        ux, uz = induced_velocity(xn, zn, wake.x, wake.z, self._inducing(wake, xn[-1]), c4)
        u_n, w_n = to_body(ux, uz, alpha)
        return (g.project @ (etax_q * (g.interp @ u_n)) - g.project_nodes @ w_n) / self.config.u_ref

    def quasi_steady(self, body: BodyState) -> np.ndarray:
        """A_0…A_M of the body's motion alone, without free vortices: thin-aerofoil theory of the
        current camber line (e.g. a steady flap: A_0 = α + β(1 − θ_h/π) to first order)."""
        body.validate(self.config.alpha_limit, self.config.beta_limit)
        u = body.u if body.u is not None else self.config.u_ref
        return self.grid.project @ self._kinematic_downwash(body, u)[2] / self.config.u_ref

    # ------------------------------------------------------------------ the step
    def step(self, body: BodyState, dt: float) -> Loads:
        """Advance by ``dt`` to the body state ``body`` (at the end of the step); see the contract above."""
        cfg = self.config
        if not isinstance(body, BodyState):
            raise ValueError(f"step: body must be a BodyState, got {type(body).__name__}")
        try:
            dt = float(dt)
        except (TypeError, ValueError):
            raise ValueError(f"step: dt = {dt!r}: not a real number") from None
        if not (math.isfinite(dt) and dt > 0.0):
            raise ValueError(f"step: dt = {dt!r}: must be finite and > 0")
        body.validate(cfg.alpha_limit, cfg.beta_limit)
        n = max(1, math.ceil(dt / cfg.dt * (1.0 - 1e-12)))
        if n > MAX_SUBSTEPS:
            raise ValueError(f"step: dt = {dt!r} needs {n} sub-steps of config.dt = {cfg.dt!r} (limit {MAX_SUBSTEPS})")
        st = self._st
        if n == 1:
            bodies = [body]
        else:
            start = st.body if st.body is not None else extrapolated_start(body, dt)
            bodies = hermite_states(start, body, dt, n)
            for k, b in enumerate(bodies[:-1], start=1):
                try:
                    b.validate(cfg.alpha_limit, cfg.beta_limit)
                except ValueError as exc:
                    raise ValueError(f"step: interpolated sub-step {k}/{n}: {exc}") from None
        h = dt / n
        loads = None
        for k, b in enumerate(bodies):
            st, loads = self._advance(st, b, h, want_loads=(k == n - 1))
        self._st = st  # commit only when every sub-step succeeded
        return loads

    def _advance(self, st: _State, body: BodyState, dt: float, want_loads: bool = True):
        cfg, g, scheme = self.config, self.grid, self.config.scheme
        c, U = cfg.chord, cfg.u_ref
        t1 = st.time + dt
        uf1 = body.u if body.u is not None else U
        uf0 = (st.body.u if st.body.u is not None else U) if st.body is not None else uf1
        x_piv = st.x_pivot - 0.5 * (uf0 + uf1) * dt
        alpha, ad, hd = body.alpha, body.alpha_dot, body.h_dot
        ca, sa = math.cos(alpha), math.sin(alpha)

        # geometry at t1: camber line at the nodes and at the quadrature points
        eta_d_n, _, _ = self.deformation.shape(g.xc, body)
        eta_n = self._eta_af_nodes + c * eta_d_n
        xn, zn = to_inertial(self._x_rel_nodes, eta_n, alpha, x_piv, body.h)
        eta_q, etax_q, w_kin = self._kinematic_downwash(body, uf1)

        # the existing wake's velocity at the nodes (body axes)
        wake = st.wake
        x_te, z_te = xn[-1], zn[-1]
        ux, uz = induced_velocity(xn, zn, wake.x, wake.z, self._inducing(wake, x_te),
                                  self._plate_core4_of(wake.x, wake.z, wake.kind, x_te, z_te))
        u_n, w_n = to_body(ux, uz, alpha)

        # Fourier coefficients of the body motion and the existing wake
        a_base = (g.project @ (w_kin + etax_q * (g.interp @ u_n)) - g.project_nodes @ w_n) / U

        def unit_influence(px, pz, kind):
            px, pz = np.array([px]), np.array([pz])
            vx, vz = induced_velocity(xn, zn, px, pz, np.ones(1),
                                      self._plate_core4_of(px, pz, np.array([kind], dtype=np.int8), x_te, z_te))
            ub, wb = to_body(vx, vz, alpha)
            return ub, (g.project @ (etax_q * (g.interp @ ub)) - g.project_nodes @ wb) / U

        # new TEV: placement, then Kelvin (1×1)
        i_t = wake.last_of(TEV)
        pt = None
        if i_t >= 0:
            f = scheme.tev_fraction
            pt = (x_te + f * (wake.x[i_t] - x_te), z_te + f * (wake.z[i_t] - z_te))
            if scheme.keep_sides and (pt[0] - x_te) * ca - (pt[1] - z_te) * sa <= 0.0:
                # The last TEV was swept back over the aerofoil: a TEV placed towards it would sit on
                # the plate, where the bound circulation cancels it (the Kelvin row's coefficient
                # 1 + dΓ_b/dΓ_t → 0, and Γ_t blows up). Start again behind the trailing edge.
                pt = None
        if pt is None:
            pt = (x_te + scheme.tev_first_offset * uf1 * dt, z_te)
        ub_t, a_t = unit_influence(pt[0], pt[1], TEV)
        s_free = wake.total_circulation() + st.gamma_removed
        sol = solve_tev(a_base, a_t, s_free, c, U)

        # LEV when the leading-edge suction exceeds its critical value (2×2)
        shed = cfg.lesp_crit is not None and abs(sol.a[0]) > cfg.lesp_crit
        ub_l = None
        if shed:
            x_le, z_le = xn[0], zn[0]
            i_l = wake.last_of(LEV)
            if st.lev_active and i_l >= 0:
                pl = (x_le + (wake.x[i_l] - x_le) / 3.0, z_le + (wake.z[i_l] - z_le) / 3.0)
            else:  # first LEV of an episode: half a step of the flow's motion relative to the LE
                xr, er = self._x_rel_nodes[0], eta_n[0]
                _, _, rate_le = self.deformation.shape(g.xc[:1], body)
                er_dot = c * rate_le[0]
                vx_le = -uf1 + ad * (-xr * sa + er * ca) + er_dot * sa
                vz_le = hd + ad * (-xr * ca - er * sa) + er_dot * ca
                pl = (x_le - 0.5 * dt * vx_le, z_le - 0.5 * dt * vz_le)
            ub_l, a_l = unit_influence(pl[0], pl[1], LEV)
            target = math.copysign(cfg.lesp_crit, sol.a[0])
            sol = solve_tev_lev(a_base, a_t, a_l, s_free, target, c, U)
            new = wake.appended([pt[0], pl[0]], [pt[1], pl[1]], [sol.gamma_tev, sol.gamma_lev], [TEV, LEV], t1)
        else:
            new = wake.appended(pt[0], pt[1], sol.gamma_tev, TEV, t1)
        a = sol.a
        if not np.all(np.isfinite(a)):
            raise FloatingPointError(f"step: the Fourier coefficients are not finite at t = {t1!r}")

        # rates and loads
        gamma_le = st.gamma_le + sol.gamma_lev
        a_dot = _backward_rate(a, st.a_prev, st.a_prev2, dt, st.dt_prev, st.n_hist, scheme.rate_order)
        gle_dot = 0.0
        if scheme.lev_pressure_correction:
            gle_dot = _backward_rate(gamma_le, st.gamma_le, st.gamma_le_prev, dt, st.dt_prev, st.n_hist, scheme.rate_order)
        loads = None
        if want_loads:
            u_total = u_n + sol.gamma_tev * ub_t + (sol.gamma_lev * ub_l if ub_l is not None else 0.0)
            u_q = g.interp @ u_total
            if self._closed_form:
                coef = closed_form_loads(g, a, a_dot, gle_dot, uf1 * ca + hd * sa, u_q, alpha, c, U, cfg.pivot,
                                         scheme.cm_a1_coeff)
            else:
                v_t = uf1 * ca + hd * sa - ad * eta_q + u_q
                coef = pressure_loads(g, a, a_dot, gle_dot, v_t, etax_q, self._weight_q, alpha, c, U, cfg.pivot)
            qc = cfg.q_ref * c
            loads = Loads(time=t1, step=st.step + 1, cl=coef.cl, cd=coef.cd, cm=coef.cm, ch=coef.ch, cn=coef.cn,
                          cs=coef.cs, lesp=float(a[0]), gamma_bound=bound_circulation(a, c, U),
                          n_tev=new.n_tev, n_lev=new.n_lev, lift=coef.cl * qc, drag=coef.cd * qc,
                          moment=coef.cm * qc * c, hinge_moment=coef.ch * qc * c,
                          gamma_tev=float(sol.gamma_tev), gamma_lev=float(sol.gamma_lev), lev_shed=bool(shed))

        # convection by the free vortices and the bound sheet (lumped at the panel midpoints)
        eta_d_p, _, _ = self.deformation.shape(g.xc_panel, body)
        xp, zp = to_inertial(self._x_rel_panel, self._eta_af_panel + c * eta_d_p, alpha, x_piv, body.h)
        gp = c * U * (g.panel_circ @ a)
        g_ind = self._inducing(new, x_te)
        if cfg.fast_summation is not None and len(new) > cfg.fast_summation:
            vx, vz = fmm_self_induced_velocity(new.x, new.z, g_ind, cfg.core_radius * c)
            bx, bz = induced_velocity(new.x, new.z, xp, zp, gp, self._panel_core4)
            vx += bx
            vz += bz
        else:  # one pass over all sources: the free vortices, then the bound sheet's panels
            vx, vz = induced_velocity(new.x, new.z, np.concatenate((new.x, xp)), np.concatenate((new.z, zp)),
                                      np.concatenate((g_ind, gp)),
                                      np.concatenate((np.full(len(new), self._core4), self._panel_core4)))
        if scheme.convection == "ab2":
            r = dt / st.dt_prev if st.dt_prev > 0 else 0.0
            have = np.isfinite(new.vx)
            ex = np.where(have, (1.0 + 0.5 * r) * vx - 0.5 * r * np.where(have, new.vx, 0.0), vx)
            ez = np.where(have, (1.0 + 0.5 * r) * vz - 0.5 * r * np.where(have, new.vz, 0.0), vz)
        else:
            ex, ez = vx, vz
        x1, z1 = new.x + dt * ex, new.z + dt * ez
        if scheme.keep_sides and st.body is not None and len(wake) > 0:
            # the vortices that existed before this step: none may have passed through the aerofoil
            m = len(wake)
            eta_d0, _, _ = self.deformation.shape(g.xc, st.body)
            before = PlatePose(self._x_rel_nodes, self._eta_af_nodes + c * eta_d0, st.body.alpha, st.x_pivot,
                               st.body.h)
            after = PlatePose(self._x_rel_nodes, eta_n, alpha, x_piv, body.h)
            xk, zk, n_crossed = keep_sides(wake.x, wake.z, before, x1[:m], z1[:m], after)
            if n_crossed:
                x1 = np.concatenate((xk, x1[m:]))
                z1 = np.concatenate((zk, z1[m:]))
        moved = new.moved(x1, z1, vx, vz)
        gamma_removed = st.gamma_removed
        a_hist = (a, st.a_prev)
        if cfg.wake.active:
            managed, removed = manage_wake(moved, x_te, z_te, cfg.wake, c, U)
            if managed is not moved:
                # The far wake changed between two steps; shift the Fourier history by the change it
                # makes on the plate, so that dA/dt (the added-mass pressure) sees no artificial jump.
                shift = (self._wake_fourier(managed, xn, zn, alpha, etax_q)
                         - self._wake_fourier(moved, xn, zn, alpha, etax_q))
                a_hist = (a + shift, st.a_prev + shift)
                moved = managed
            gamma_removed += removed

        st_new = replace(
            st, time=t1, step=st.step + 1, x_pivot=x_piv, body=body, dt_prev=dt, dt_prev2=st.dt_prev,
            n_hist=min(st.n_hist + 1, 2), a_now=a, a_prev=a_hist[0], a_prev2=a_hist[1], gamma_le=gamma_le,
            gamma_le_prev=st.gamma_le, gamma_le_prev2=st.gamma_le_prev, gamma_removed=gamma_removed,
            lev_active=bool(shed), wake=moved,
        )
        return st_new, loads


def _jsonable(d):
    import json

    return json.loads(json.dumps(d, sort_keys=True))
