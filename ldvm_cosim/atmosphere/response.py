"""The gust response of a typical section: the LDVM aerofoil coupled with the section, in a gust.

:class:`GustedAerofoil` wraps an :class:`~ldvm_cosim.aero.solver.AeroSolver` so that a coupling
master that calls ``step(body, dt)`` drives it through a gust profile: each step passes
``gust(t + dt)``, the gust reaching the leading edge at the end of the step (the solver, or the aerofoil FMU through
:class:`~ldvm_cosim.coupling.fmu_components.AeroFmu` and its ``gust_velocity`` input).
:func:`gust_response` couples it with the section from rest, through the explicit staggered or the
implicit master, in Python or as the two FMUs, and summarises the response; ``ldvm-cosim gust
SECTION.toml`` is its command line. :mod:`.envelope` compares the peaks with the linear reference
(:mod:`ldvm_cosim.theory.gust_section`).
"""

from __future__ import annotations

import math

import numpy as np

__all__ = ["MASTERS", "GustedAerofoil", "gust_response", "fmu_parameters"]

#: The coupling masters of :func:`gust_response`.
MASTERS = ("explicit", "implicit")


class GustedAerofoil:
    """An aerofoil driven through a gust by a coupling master that calls ``step(body, dt)``.

    ``step(body, dt)`` = ``solver.step(body, dt, gust(solver.time + dt))``: the gust reaching the
    leading edge at the end of the step. Every other attribute is the solver's (state, time,
    config, ...), so that a master's ``get_state`` / ``set_state`` rollback goes to the solver and
    the repeated step sees the same gust.

    Parameters
    ----------
    solver : AeroSolver or AeroFmu
        The aerofoil (anything with ``time`` and ``step(body, dt, gust=w)``).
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


def fmu_parameters(params, speed_index: float, dt: float, master: str) -> tuple[dict, dict]:
    """The parameters of the aerofoil FMU and the section FMU for the section ``params`` at U*.

    The aerofoil: pivot (1 + a)/2, no flap (hinge 1) or the hinge (1 + c)/2, step ``dt``; every
    other parameter at its default, which is the Python solver's. The section: the
    :class:`~ldvm_cosim.structure.parameters.SectionParameters` fields and U*; for the implicit
    master ``hold_loads = false`` (:mod:`ldvm_cosim.coupling.fmu_components`).

    Parameters
    ----------
    params : SectionParameters
        The typical section.
    speed_index : float
        U* = U/(b ω_α).
    dt : float
        The step [c/U].
    master : str
        "explicit" or "implicit".

    Returns
    -------
    aero, section : dict
        FMU parameter values by name.
    """
    aero = {"pivot": params.pivot_fraction, "hinge": params.hinge_fraction if params.has_flap else 1.0,
            "dt": float(dt)}
    section = {name: float(getattr(params, name)) for name in
               ("mu", "a", "x_alpha", "r_alpha2", "omega_h", "zeta_h", "zeta_alpha")}
    section.update(speed_index=float(speed_index), has_flap=params.has_flap, hold_loads=master == "explicit")
    if params.has_flap:
        section.update({name: float(getattr(params, name)) for name in
                        ("c", "x_beta", "r_beta2", "omega_beta", "zeta_beta")})
    return aero, section


def _check_positive(name: str, value) -> float:
    """``value`` as a float; ``ValueError`` naming ``name`` unless it is a finite number > 0."""
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not (math.isfinite(value) and value > 0):
        raise ValueError(f"gust_response: {name} = {value!r}: expected a finite number > 0")
    return float(value)


def gust_response(params, speed_index: float, gust, *, dt: float = 0.015, duration: float = 20.0,
                  lesp_crit: float | None = None, master: str = "explicit", fmus=None,
                  progress: bool = False) -> tuple[dict, object]:
    """The response of the section ``params`` at U* = ``speed_index`` to ``gust``, from rest.

    The master steps the section and a :class:`GustedAerofoil`: the explicit staggered master
    (:class:`~ldvm_cosim.coupling.ExplicitStaggered`, Gauss–Seidel, loads predicted as the last
    ones) or the implicit one (:class:`~ldvm_cosim.coupling.ImplicitIterative`, which rolls both
    back and repeats each step with the same gust). With ``fmus`` the components are the aerofoil
    FMU (the gust through its ``gust_velocity`` input) and the section FMU, driven by fmpy
    (:mod:`ldvm_cosim.coupling.fmu_components`); otherwise the Python solver and
    :class:`~ldvm_cosim.structure.TypicalSection`. The semichord is b = c/2 = 0.5.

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
    master : {"explicit", "implicit"}, optional
        The coupling master.
    fmus : tuple of (str or Path, str or Path), optional
        The ``LdvmAero.fmu`` and ``LdvmSection.fmu`` files: run the two FMUs instead of Python.
    progress : bool, optional
        Show a progress bar.

    Returns
    -------
    summary : dict
        Peaks of h/b, α [deg], β [deg] (when the flap moves), C_l and the gust (value and time), the
        final state, the numbers of steps and LEVs, the master and the path ("python" or "fmu").
    history : CouplingHistory
        The coupled time histories.

    Raises
    ------
    ValueError
        For an unknown ``master``, a ``dt``, ``duration`` or ``speed_index`` that is not a finite
        number > 0, or a ``lesp_crit`` with ``fmus`` (the FMU's LEV switch is not passed here).
    """
    from ..aero.solver import AeroSolver
    from ..coupling import ExplicitStaggered, ImplicitIterative
    from ..flutter.time_domain import aero_config_for
    from ..structure.section import TypicalSection

    if master not in MASTERS:
        raise ValueError(f"gust_response: master = {master!r}: expected one of {list(MASTERS)}")
    speed_index = _check_positive("speed_index", speed_index)
    dt = _check_positive("dt", dt)
    duration = _check_positive("duration", duration)
    cls = ExplicitStaggered if master == "explicit" else ImplicitIterative
    n_steps = max(1, int(round(duration / dt)))
    b = 0.5
    if fmus is None:
        config = aero_config_for(params, dt, lesp_crit)
        solver = AeroSolver(config)
        section = TypicalSection.for_aerofoil(params, config, speed_index)
        hist = cls(GustedAerofoil(solver, gust), section).run(n_steps, dt, progress=progress)
        omega_alpha = section.omega_alpha
    else:
        from ..coupling.fmu_components import AeroFmu, SectionFmu

        if lesp_crit is not None:
            raise ValueError("gust_response: lesp_crit with fmus: LEV shedding is not set on the aerofoil FMU here")
        aero_p, section_p = fmu_parameters(params, speed_index, dt, master)
        with AeroFmu(fmus[0], aero_p) as aero, SectionFmu(fmus[1], section_p) as section:
            hist = cls(GustedAerofoil(aero, gust), section).run(n_steps, dt, progress=progress)
            omega_alpha = section.model.omega_alpha
    col = hist.columns
    t = col["t"]
    out = {"speed_index": float(speed_index), "omega_alpha": float(omega_alpha), "dt": float(dt),
           "duration": float(t[-1]), "n_steps": int(t.size), "lesp_crit": lesp_crit, "master": master,
           "path": "python" if fmus is None else "fmu"}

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
    if master == "implicit":
        out["mean_iterations"] = float(hist.mean_iterations)
        out["unconverged_steps"] = int(hist.unconverged_steps)
    return out, hist
