"""From the FMU's parameter values to a :class:`SolverConfig` and the recording options.

FMI variables cannot be ``None``, so the optional settings of :class:`SolverConfig` are encoded:

* ``hinge = 1.0`` — no flap (``SolverConfig.hinge = None``);
* ``lev_shedding = false`` — ``lesp_crit = None`` (never shed an LEV), whatever ``lesp_crit`` says;
* ``wake_remove_beyond <= 0`` / ``wake_merge_beyond <= 0`` — that wake management is off (``None``).

Every other parameter maps one to one onto the field of the same name. ``SolverConfig`` validates
itself and raises ``ValueError`` naming the field; :func:`solver_config` re-words it with the FMU
parameter's name.
"""

from __future__ import annotations

from dataclasses import dataclass

from ...aero.config import SolverConfig, WakeManagement

__all__ = ["solver_config", "RecordingOptions", "recording_options"]


def _optional_distance(value: float) -> float | None:
    return float(value) if value > 0.0 else None


def solver_config(p: dict) -> SolverConfig:
    """The solver configuration for the parameter values ``p`` (name -> value).

    Raises ``ValueError`` with a message that names the FMU parameter and its value.
    """
    try:
        wake = WakeManagement(
            remove_beyond=_optional_distance(p["wake_remove_beyond"]),
            merge_beyond=_optional_distance(p["wake_merge_beyond"]),
            merge_tolerance=float(p["wake_merge_tolerance"]),
        )
        return SolverConfig(
            foil=str(p["foil"]).strip(),
            pivot=float(p["pivot"]),
            hinge=float(p["hinge"]),
            lesp_crit=float(p["lesp_crit"]) if p["lev_shedding"] else None,
            dt=float(p["dt"]),
            chord=float(p["chord"]),
            u_ref=float(p["u_ref"]),
            rho=float(p["rho"]),
            n_nodes=int(p["n_nodes"]),
            n_fourier=int(p["n_fourier"]),
            core_radius=float(p["core_radius"]),
            scheme=str(p["scheme"]).strip(),
            wake=wake,
            alpha_limit=float(p["alpha_limit"]),
            beta_limit=float(p["beta_limit"]),
        )
    except ValueError as exc:
        text = str(exc)
        for prefix, name in (("WakeManagement.remove_beyond", "wake_remove_beyond"),
                             ("WakeManagement.merge_beyond", "wake_merge_beyond"),
                             ("WakeManagement.merge_tolerance", "wake_merge_tolerance")):
            text = text.replace(prefix, f"parameter {name} ({prefix})")
        if text.startswith("SolverConfig."):
            text = "parameter " + text[len("SolverConfig."):]
        raise ValueError(f"invalid FMU parameters: {text}") from None
    except (OSError, LookupError) as exc:  # e.g. a foil coordinate file that cannot be read
        raise ValueError(f"invalid FMU parameters: {exc}") from None


@dataclass(frozen=True)
class RecordingOptions:
    """Where and how often to record (``path`` empty: no recording)."""

    path: str
    snapshot_every: int


def recording_options(p: dict) -> RecordingOptions:
    every = int(p["snapshot_every"])
    if every < 0:
        raise ValueError(f"invalid FMU parameters: parameter snapshot_every = {every}: must be >= 0")
    return RecordingOptions(path=str(p["record_path"]).strip(), snapshot_every=every)
