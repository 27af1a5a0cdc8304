"""Advice on the settings of a run that shed leading-edge vortices, from the product's measurements.

With LEV shedding the LDVM's results depend on the time step, the chord resolution and the LEVs'
convection in ways that small-amplitude runs never show, and a user who sets up an LEV run like a
small-amplitude one gets no error, only numbers that are less converged or noisier than they look.
The rules here are the ones the measurements of docs/formulation.md §12 support; each names the
setting, what was measured and what to change. The command line prints them under a run's summary
(``"advice"`` in its JSON); the solver never reads them, and a run that sheds no LEV gets none.

Time steps are compared in chord-transit times, ``dt · u_ref / chord`` [c/U].

The rules:

1. ``dt`` above :data:`LEV_DT_FOR_MEANS`: cycle means can lie a few per cent from the converged limit.
2. ``n_nodes`` below :data:`LEV_NODES` at a ``dt`` at or below :data:`LEV_DT_FOR_MEANS`: the loads
   carry step-scale noise from the chord resolution.
3. ``dt`` below :data:`LEV_DT_SPIKES` without ``Scheme.plate_core_swept_tev``: single runs spike;
   below :data:`LEV_DT_SPIKES_WITH_CORE`, they still can with it.
4. Euler convection of the LEVs: smooth loads, means that have not converged.
5. A flap: the hinge moment is the noisiest load.
6. Always: one run is one sample; compare cycle means with their standard errors, or replicas.
"""

from __future__ import annotations

from dataclasses import dataclass

from .aero.config import SolverConfig

__all__ = ["Advice", "lev_advice", "LEV_DT_FOR_MEANS", "LEV_NODES", "LEV_DT_SPIKES", "LEV_DT_SPIKES_WITH_CORE"]

LEV_DT_FOR_MEANS = 0.0075
"""[c/U] At or below this step the ensemble means of both measured LEV cases are within 2 % of the finest step's."""
LEV_NODES = 140
"""Chord nodes that take the step-scale (chord-resolution) noise out of LEV loads at dt ≤ 0.0075."""
LEV_DT_SPIKES = 0.0025
"""[c/U] Below this step single LEV runs of the reference kinematics spike (the default scheme)."""
LEV_DT_SPIKES_WITH_CORE = 0.00175
"""[c/U] Below this step they can still spike with ``Scheme(plate_core_swept_tev=True)``."""


@dataclass(frozen=True)
class Advice:
    """One rule that a run's settings meet.

    Attributes
    ----------
    setting : str
        The setting it is about: ``"dt"``, ``"n_nodes"``, ``"scheme.plate_core_swept_tev"``,
        ``"scheme.lev_convection"``, ``"hinge"`` or ``"replicas"``.
    message : str
        What was measured and what to change, in a sentence or two.
    """

    setting: str
    message: str

    def as_dict(self) -> dict:
        """``{"setting": ..., "message": ...}``, for JSON."""
        return {"setting": self.setting, "message": self.message}


def lev_advice(config: SolverConfig, shed_levs: bool) -> list[Advice]:
    """The rules (module docstring) that apply to a run with ``config``.

    Parameters
    ----------
    config : SolverConfig
        The run's solver settings.
    shed_levs : bool
        Whether the run shed at least one LEV; without LEVs no rule applies.

    Returns
    -------
    list of Advice
        In the order of the module docstring's list; empty when ``shed_levs`` is False.
    """
    if not shed_levs:
        return []
    dt = config.dt * config.u_ref / config.chord
    sch = config.scheme
    out = []
    if dt > LEV_DT_FOR_MEANS:
        out.append(Advice("dt", (
            f"dt = {dt:.4g} c/U with LEVs: cycle means can lie a few per cent from the converged limit "
            f"(measured: CT and CP +4 % at dt 0.015 in a heavy-shedding case; CP -4.5 % from dt 0.015 to "
            f"0.005 at St 0.45); use dt ≤ {LEV_DT_FOR_MEANS} c/U where 2 % matters")))
    elif config.n_nodes < LEV_NODES:
        out.append(Advice("n_nodes", (
            f"n_nodes = {config.n_nodes} at dt = {dt:.4g} c/U with LEVs: the loads carry step-scale noise "
            f"from the chord resolution, growing as dt shrinks (with 70 nodes up to 60 % of Cm's variance "
            f"above 30× the motion frequency at dt 0.005); use n_nodes = {LEV_NODES}, n_fourier = {LEV_NODES // 2}")))
    if dt < LEV_DT_SPIKES and not sch.plate_core_swept_tev:
        out.append(Advice("scheme.plate_core_swept_tev", (
            f"dt = {dt:.4g} c/U with LEVs: below {LEV_DT_SPIKES} single runs spike when a TEV is swept back "
            "over the plate (3 of 8 replicas at dt 0.00175, |Δ²Cl| up to 85); set "
            "Scheme(plate_core_swept_tev=True), which made it 1 of 8, to 16")))
    elif dt < LEV_DT_SPIKES_WITH_CORE:
        out.append(Advice("scheme.plate_core_swept_tev", (
            f"dt = {dt:.4g} c/U with LEVs: below {LEV_DT_SPIKES_WITH_CORE} single runs can spike even with "
            "the swept-TEV core (1 of 4 replicas at dt 0.00125); check the loads for bursts, or use a larger dt")))
    if (sch.lev_convection or sch.convection) == "euler":
        out.append(Advice("scheme.lev_convection", (
            "Euler convection of the LEVs: smooth loads, but the means have not converged in dt (CT 8.5 % "
            "higher at dt 0.005 than at 0.015, 5.8 % above the default's at 0.00125); use AB2, the default, "
            "for means")))
    if config.has_flap:
        out.append(Advice("hinge", (
            "a flap with LEVs: Ch is the noisiest load (4–12 % of its variance above 10× the motion "
            "frequency, from LEVs passing over the flap); quote Ch and the hinge power as cycle means with "
            "their standard errors")))
    out.append(Advice("replicas", (
        "with LEVs one run is one sample of an irregular shedding: compare runs by their cycle means "
        "and standard errors, or by replicas (a sweep's [run] replicas = N), never step by step")))
    return out
