"""The explicit staggered master (conventional serial staggered scheme, or its parallel variant).

One step from t to t + dt (``scheme="gauss-seidel"``, the default: serial, structure first):

1. the structure steps with a prediction of the loads at t + dt (by default the last loads the
   aerofoil gave, Q_n; see :class:`~.predictors.LoadPredictor`) and returns the motion at t + dt;
2. the aerofoil steps to that motion and answers with the loads at t + dt;
3. the structure is given those loads as the force acting at t + dt (``set_loads``), so its next
   step starts from the aerofoil's actual answer.

``scheme="jacobi"`` (parallel): both components step from what was known at t. Step 1 is the same;
in step 2 the aerofoil is given the motion at **t** (the structure's state before its step) as its
end-of-step state, so the motion it sees lags the structure's by one step. This is what a parallel
fixed-step master does with two FMUs whose outputs are connected to each other's inputs (libcosim's
``fixed_step_algorithm``: every FMU steps from t with the inputs set at t, then the outputs are
transferred); with the "last" predictor it reproduces such a master exactly.

Each component steps once per coupled step, and nothing is iterated or rolled back (except the
structure, when the aerofoil refuses the motion it predicted, so that both stay at t). The loads
lag the motion (by about half a step with the "last" predictor), which is inaccurate, and for light
sections (small mass ratio μ: the aerofoil's apparent mass comparable with the structure's)
unstable; see :class:`~.implicit.ImplicitIterative`.
"""

from __future__ import annotations

import numpy as np

from ..aero.state import BodyState
from .components import Master
from .predictors import LoadPredictor

__all__ = ["ExplicitStaggered", "SCHEMES"]

SCHEMES = ("gauss-seidel", "jacobi")


class ExplicitStaggered(Master):
    """Explicit staggered coupling of ``aero`` and ``structure`` (see the module docstring).

    Parameters
    ----------
    aero, structure
        The components (:mod:`.components`).
    initial : BodyState, optional
        The body state at the start (both components are reset to it when ``reset``; default the
        structure's current state).
    predictor : str, optional
        "last", "linear" or "quadratic" (:class:`~.predictors.LoadPredictor`).
    reset : bool, optional
        As for :class:`~.components.Master`.
    scheme : str, optional
        "gauss-seidel" (serial, default) or "jacobi" (parallel: the aerofoil sees the motion one step
        late; see the module docstring).

    Raises
    ------
    ValueError
        On an unknown ``scheme`` (or as for :class:`~.components.Master`).
    """

    name = "explicit"

    def __init__(self, aero, structure, initial: BodyState | None = None, predictor: str = "last",
                 reset: bool = True, scheme: str = "gauss-seidel"):
        if scheme not in SCHEMES:
            raise ValueError(f"explicit: scheme = {scheme!r}: must be one of {list(SCHEMES)}")
        super().__init__(aero, structure, initial, reset)
        self.predictor = LoadPredictor(predictor)
        self.scheme = scheme

    def advance(self, dt: float):
        """One staggered step (see the module docstring).

        If the aerofoil refuses the motion, the structure goes back to t too and the error propagates.

        Parameters
        ----------
        dt : float
            The communication step [time unit].

        Returns
        -------
        tuple
            (BodyState at t + dt, loads, info with one iteration and NaN residuals).
        """
        s = self.structure
        q_pred = self.predictor.predict(getattr(s, "force", np.zeros_like(self.scale)))
        saved = s.get_state() if callable(getattr(s, "get_state", None)) else None
        before = s.body_state() if self.scheme == "jacobi" else None
        body = s.step(q_pred, dt)
        try:
            loads = self.aero.step(body if before is None else before, dt)
        except BaseException:
            if saved is not None:   # the aerofoil refused the motion: the structure goes back too
                s.set_state(saved)
            raise
        s.set_loads(loads)
        self.predictor.push(s.generalised_force(loads))
        self._commit(dt)
        return body, loads, {"iterations": 1, "residual": float("nan"), "motion_residual": float("nan"),
                             "converged": 1.0}
