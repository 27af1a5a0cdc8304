"""The gust response of a typical section: the LDVM aerofoil coupled with the section, in a gust.

:class:`GustedAerofoil` wraps an :class:`~ldvm_cosim.aero.solver.AeroSolver` so that a coupling
master that calls ``step(body, dt)`` drives it through a gust profile: each step passes
``gust(t + dt)``, the gust reaching the leading edge at the end of the step. :func:`gust_response`
runs the explicit staggered master (:func:`ldvm_cosim.flutter.time_domain.coupled_run`) from rest
and summarises the response; ``ldvm-cosim gust SECTION.toml`` is its command line.
"""

from __future__ import annotations

import math

import numpy as np

__all__ = ["GustedAerofoil", "gust_response"]


class GustedAerofoil:
    """An aerofoil driven through a gust by a coupling master that calls ``step(body, dt)``.

    ``step(body, dt)`` = ``solver.step(body, dt, gust(solver.time + dt))``: the gust reaching the
    leading edge at the end of the step. Every other attribute is the solver's (state, time,
    config, ...).

    Parameters
    ----------
    solver : AeroSolver
        The aerofoil.
    gust : callable
        ``t -> w`` (:mod:`ldvm_cosim.atmosphere.profiles`).
    """

    def __init__(self, solver, gust):
        self.solver = solver
        self.gust = gust

    def step(self, body, dt):
        """One solver step with the gust at the end of the step.

        Parameters
        ----------
        body : BodyState
            The body's state at the end of the step.
        dt : float
            The step [time unit].

        Returns
        -------
        object
            What ``AeroSolver.step`` returns.
        """
        return self.solver.step(body, dt, gust=self.gust(self.solver.time + dt))

    def __getattr__(self, name):
        """The solver's attribute ``name``."""
        return getattr(self.solver, name)


def gust_response(params, speed_index: float, gust, *, dt: float = 0.015, duration: float = 20.0,
                  lesp_crit: float | None = None, progress: bool = False) -> tuple[dict, object]:
    """The response of the section ``params`` at U* = ``speed_index`` to ``gust``, from rest.

    The explicit staggered master (:func:`ldvm_cosim.flutter.time_domain.coupled_run`) steps the
    section and a :class:`GustedAerofoil`. The semichord is b = c/2 = 0.5.

    Parameters
    ----------
    params : SectionParameters
        The typical section.
    speed_index : float
        U* = U/(b ω_α).
    gust : callable
        The gust profile, ``t -> w`` in units of U (the aerofoil is non-dimensional: c = U = 1).
    dt, duration : float
        Aerofoil step and run length [c/U].
    lesp_crit : float or None
        LEV shedding (None: off).
    progress : bool, optional
        Show a progress bar.

    Returns
    -------
    summary : dict
        Peaks of h/b, α [deg], β [deg] (when the flap moves), C_l and the gust (value and time), the
        final state, the numbers of steps and LEVs.
    history : CouplingHistory
        The coupled time histories.
    """
    from ..aero.state import BodyState
    from ..flutter.time_domain import coupled_run

    hist, section = coupled_run(params, speed_index, dt=dt, duration=duration, initial=BodyState(),
                                master="explicit", lesp_crit=lesp_crit, progress=progress,
                                aero_wrapper=lambda solver: GustedAerofoil(solver, gust))
    col = hist.columns
    t = col["t"]
    b = 0.5
    out = {"speed_index": float(speed_index), "omega_alpha": float(section.omega_alpha), "dt": float(dt),
           "duration": float(t[-1]), "n_steps": int(t.size), "lesp_crit": lesp_crit}

    def peak(y):
        """The value of ``y`` of largest magnitude and its time."""
        i = int(np.argmax(np.abs(y)))
        return {"value": float(y[i]), "t": float(t[i])}

    w = np.array([gust(tk) for tk in t])
    out["gust_peak"] = peak(w)
    out["h_over_b_peak"] = peak(col["h"] / b)
    out["alpha_deg_peak"] = peak(np.degrees(col["alpha"]))
    if "beta" in col and np.any(col["beta"] != 0):
        out["beta_deg_peak"] = peak(np.degrees(col["beta"]))
    out["cl_peak"] = peak(col["cl"])
    out["final"] = {"h_over_b": float(col["h"][-1] / b), "alpha_deg": float(math.degrees(col["alpha"][-1])),
                    "cl": float(col["cl"][-1])}
    if "n_lev" in col:
        out["n_lev"] = int(col["n_lev"][-1])
    return out, hist
