"""Filling the protobuf messages from the solver: one reusable ``Step`` message, fresh snapshots.

Kept free of any file handling so that the recorder and the live viewer share it.
"""

from __future__ import annotations

import math

import numpy as np

from .schema import STEP_FIELDS, STEP_TYPE, WAKE_TYPE, message_classes

__all__ = ["StepFiller", "snapshot_message", "flap_line", "INPUT_FIELDS", "LOAD_FIELDS", "MODAL_FIELDS"]

INPUT_FIELDS = ("alpha", "alpha_dot", "h", "h_dot", "beta", "beta_dot")
#: The repeated Step fields, one entry per mode: BodyState.q, BodyState.q_dot, Loads.q_force.
MODAL_FIELDS = ("q", "q_dot", "q_force")
# Step fields that come from Loads under the same name (everything but the bookkeeping ones).
_NOT_FROM_LOADS = {"step", "t", "dt", "u", "u_is_reference", "gust", *INPUT_FIELDS, *MODAL_FIELDS}
LOAD_FIELDS = tuple(name for name, *_ in STEP_FIELDS if name not in _NOT_FROM_LOADS)
_FIELD_TYPE = {name: ftype for name, _, ftype, _, _ in STEP_FIELDS}


class StepFiller:
    """Fills one pre-built ``Step`` message per call and returns it, ready to serialise.

    The message object and the per-field converters are built once, so a step costs a few dozen
    attribute assignments and one ``SerializeToString`` (no dicts, no dataclass conversion).

    Parameters
    ----------
    u_ref : float
        The reference speed U [length/time], written when the body state has no speed of its own.
    n_modes : int, optional
        The solver's number of modes: with modes, ``q``, ``q_dot`` and ``q_force`` are written
        every step; without, they stay empty (the message's bytes are those of a rigid foil's).

    Attributes
    ----------
    message : Step
        The reused protobuf message.
    """

    def __init__(self, u_ref: float, n_modes: int = 0):
        self.u_ref = float(u_ref)
        self.n_modes = int(n_modes)
        self.message = message_classes()[STEP_TYPE]()
        conv = {"double": float, "uint32": int, "uint64": int, "bool": bool}
        self._loads = tuple((name, conv[_FIELD_TYPE[name]]) for name in LOAD_FIELDS)

    def fill(self, state, dt: float, loads, gust: float = 0.0):
        """Set every field from the body ``state`` (end of step), ``dt``, the solver's ``loads`` and
        the step's ``gust``.

        Parameters
        ----------
        state : BodyState
            The body state at the end of the step; ``state.u`` None: ``u`` = U and ``u_is_reference``.
        dt : float
            The step [time unit].
        loads : Loads
            The solver's loads of the step.
        gust : float, optional
            The vertical gust velocity that reached the leading edge at the end of the step
            [length / time unit], positive up.

        Returns
        -------
        Step
            The filled message (the same object every call).
        """
        m = self.message
        m.step = int(loads.step)
        m.gust = float(gust)
        m.t = float(loads.time)
        m.dt = float(dt)
        m.alpha = float(state.alpha)
        m.alpha_dot = float(state.alpha_dot)
        m.h = float(state.h)
        m.h_dot = float(state.h_dot)
        m.beta = float(state.beta)
        m.beta_dot = float(state.beta_dot)
        if state.u is None:
            m.u = self.u_ref
            m.u_is_reference = True
        else:
            m.u = float(state.u)
            m.u_is_reference = False
        for name, cast in self._loads:
            setattr(m, name, cast(getattr(loads, name)))
        if self.n_modes:
            m.q[:] = state.q
            m.q_dot[:] = state.q_dot
            m.q_force[:] = [float(v) for v in loads.q_force]
        return m


def flap_line(cx: np.ndarray, cz: np.ndarray, hinge) -> tuple[np.ndarray, np.ndarray]:
    """The flap as a line strip: the hinge point, then the camber nodes aft of it (LE first input).

    A node is aft of the hinge when it is farther from the leading edge than the hinge is; this is
    exact for a deflected flap on any mildly cambered foil (flap rotation keeps the distance order
    for |beta| < 90 deg) and needs no knowledge of the solver's node layout.

    Parameters
    ----------
    cx, cz : ndarray
        The camber nodes [length], leading edge first.
    hinge : tuple of float or None
        The hinge point (x, z); None: no flap.

    Returns
    -------
    tuple of ndarray
        (x, z) of the strip; empty without a flap.
    """
    if hinge is None or cx.size == 0:
        return np.empty(0), np.empty(0)
    hx, hz = float(hinge[0]), float(hinge[1])
    d_hinge = math.hypot(hx - cx[0], hz - cz[0])
    aft = np.hypot(cx - cx[0], cz - cz[0]) > d_hinge
    return np.concatenate([[hx], cx[aft]]), np.concatenate([[hz], cz[aft]])


def snapshot_message(solver):
    """A ``WakeSnapshot`` message of the solver's current wake and deformed camber line.

    Parameters
    ----------
    solver : AeroSolver
        The solver.

    Returns
    -------
    WakeSnapshot
        A fresh message: vortex positions, strengths, kinds, ages and births, camber line, hinge and
        flap, and the gust field (the solver's gust history: points and upstream value; left empty
        while every gust input so far was 0, so a still-air snapshot costs no byte more).
    """
    wake = solver.wake
    t = float(solver.time)
    birth = np.asarray(wake.birth, dtype=np.float64)
    cx, cz = solver.camber_line()
    cx = np.asarray(cx, dtype=np.float64)
    cz = np.asarray(cz, dtype=np.float64)
    hinge = solver.hinge_point()
    fx, fz = flap_line(cx, cz, hinge)
    msg = message_classes()[WAKE_TYPE](
        step=int(solver.step_count),
        t=t,
        x=np.asarray(wake.x, dtype=np.float64).tolist(),
        z=np.asarray(wake.z, dtype=np.float64).tolist(),
        gamma=np.asarray(wake.gamma, dtype=np.float64).tolist(),
        kind=np.asarray(wake.kind, dtype=np.int64).tolist(),
        age=(t - birth).tolist(),
        birth=birth.tolist(),
        camber_x=cx.tolist(),
        camber_z=cz.tolist(),
        has_hinge=hinge is not None,
        hinge_x=float(hinge[0]) if hinge is not None else 0.0,
        hinge_z=float(hinge[1]) if hinge is not None else 0.0,
        flap_x=fx.tolist(),
        flap_z=fz.tolist(),
    )
    history = getattr(solver, "gust_history", None)
    if history is not None and not history.is_zero() and history.x.shape[0] > 0:
        gx, gw, _, w_up = history.field()
        msg.gust_x.extend(gx.tolist())
        msg.gust_w.extend(gw.tolist())
        msg.gust_upstream = float(w_up)
    return msg
