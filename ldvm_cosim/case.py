"""Case files: one TOML file describes a run (solver, motion, duration, outputs, recording).

    [solver]      any SolverConfig field (foil, pivot, hinge, lesp_crit, dt, chord, u_ref, rho,
                  n_nodes, n_fourier, core_radius, scheme); [solver.wake] WakeManagement fields;
                  [solver.scheme] Scheme fields (the convergent default with these changed), in
                  place of a scheme name.
                  Angles given as *_deg keys are converted (alpha_limit_deg, beta_limit_deg).
    [motion]      kind = constant | harmonic | eldredge | tabulated | anderson, and its parameters
                  (see ldvm_cosim.motion.motion_from_dict; *_deg keys are degrees).
    [motion.modes]  with [solver] modes = [...] (required then): the prescribed modal
                  coordinates q_j = mean_j + amp_j cos(ωt + phase_j), lists amp, phase_deg (or
                  phase), mean of one value per mode, and k or omega (default: the motion's own
                  frequency); see ldvm_cosim.modal_motion.modes_from_dict.
    [run]         duration (time units) or cycles (periodic motions) or n_steps; output (a .csv or
                  .npz path for the time histories, relative to the case file).
    [recording]   path (an .mcap file, relative to the case file) and snapshot_every.
    [gust]        optional: kind = sharp | one_minus_cosine | harmonic | tabulated, and its
                  parameters (see ldvm_cosim.atmosphere.profiles.gust_from_dict).
    [structure]   optional: kind = "plate", a chordwise-flexible plate whose modes are the camber
                  line's (stiffness or frequency_ratio, mass_ratio, modes, support, damping,
                  coupling; see ldvm_cosim.flexible). The solver's modes are then the plate's
                  ([solver] modes and [motion.modes] are refused) and the run is coupled.

Unknown sections or keys are errors that name them.
"""

from __future__ import annotations

import math
import sys
from dataclasses import dataclass, field, fields
from pathlib import Path

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover
    import tomli as tomllib

from .aero.config import Scheme, SolverConfig, WakeManagement
from .motion import Motion, motion_from_dict

__all__ = ["Case", "load_case", "parse_case", "demo_case_text"]

_SECTIONS = {"solver", "motion", "run", "recording", "gust", "structure"}
_RUN_KEYS = {"duration", "cycles", "n_steps", "output"}
_REC_KEYS = {"path", "snapshot_every"}


@dataclass
class Case:
    """One run described by a case file.

    Parameters
    ----------
    config : SolverConfig
        The solver configuration ([solver]).
    motion : Motion
        The prescribed motion ([motion]).
    n_steps : int
        The number of steps of ``config.dt`` (from duration, cycles or n_steps).
    period : float or None
        The motion's period [time unit] (None for a motion that is not periodic).
    output : Path or None, optional
        The time histories' path (.csv or .npz).
    record_path : Path or None, optional
        The recording's path (.mcap).
    snapshot_every : int, optional
        Steps between wake snapshots in the recording.
    source : str, optional
        The case file's text.
    name : str, optional
        The case's name (the file's stem).
    raw : dict, optional
        The parsed TOML.
    gust : object, optional
        A gust profile t -> w (ldvm_cosim.atmosphere), or None.
    structure : PlateSpec or None, optional
        The flexible plate of a [structure] section (:mod:`ldvm_cosim.flexible`), or None.
    """

    config: SolverConfig
    motion: Motion
    n_steps: int
    period: float | None
    output: Path | None = None
    record_path: Path | None = None
    snapshot_every: int = 10
    source: str = ""
    name: str = "case"
    raw: dict = field(default_factory=dict)
    gust: object = None  # a gust profile t -> w (ldvm_cosim.atmosphere), or None
    structure: object = None  # a ldvm_cosim.flexible.PlateSpec, or None (a prescribed run)


def _solver_config(d: dict) -> SolverConfig:
    """The configuration of a [solver] section (*_deg angles converted; unknown keys refused)."""
    d = dict(d)
    wake = d.pop("wake", None)
    for key in ("alpha_limit", "beta_limit"):
        if f"{key}_deg" in d:
            d[key] = math.radians(float(d.pop(f"{key}_deg")))
    known = {f.name for f in fields(SolverConfig)}
    unknown = sorted(set(d) - known)
    if unknown:
        raise ValueError(f"case [solver]: unknown keys {unknown}; known: {sorted(known - {'wake'})}")
    if wake is not None:
        wk = {f.name for f in fields(WakeManagement)}
        bad = sorted(set(wake) - wk)
        if bad:
            raise ValueError(f"case [solver.wake]: unknown keys {bad}; known: {sorted(wk)}")
        d["wake"] = WakeManagement(**wake)
    if isinstance(d.get("scheme"), dict):
        sk = {f.name for f in fields(Scheme)}
        bad = sorted(set(d["scheme"]) - sk)
        if bad:
            raise ValueError(f"case [solver.scheme]: unknown keys {bad}; known: {sorted(sk - {'name'})}")
        d["scheme"] = Scheme(**{"name": "custom", **d["scheme"]})
    return SolverConfig(**d)


def parse_case(text: str, base: Path | None = None, name: str = "case") -> Case:
    """A case from the text of a case file.

    Parameters
    ----------
    text : str
        The TOML text (module docstring).
    base : Path or None, optional
        The directory relative paths are taken from (default: the working directory).
    name : str, optional
        The case's name.

    Returns
    -------
    Case
        The case.

    Raises
    ------
    ValueError
        For text that is not valid TOML, unknown sections or keys (named), a missing [motion]
        section, a run of no length or of fewer than one step, cycles of a motion that is not
        periodic, or snapshot_every < 1.
    """
    try:
        raw = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise ValueError(f"case file: not valid TOML ({exc})") from None
    unknown = sorted(set(raw) - _SECTIONS)
    if unknown:
        raise ValueError(f"case file: unknown sections {unknown}; known: {sorted(_SECTIONS)}")
    if "motion" not in raw:
        raise ValueError("case file: a [motion] section is required")
    config = _solver_config(raw.get("solver", {}))
    structure = None
    if "structure" in raw:
        from .flexible import structure_from_dict

        if config.n_modes:
            raise ValueError("case [solver]: modes with [structure]: the modes are the plate's (set them in "
                             "[structure] modes and support)")
        if isinstance(raw["motion"], dict) and "modes" in raw["motion"]:
            raise ValueError("case [motion.modes] with [structure]: the modal coordinates are the plate's, "
                             "not prescribed; drop [motion.modes]")
        if "gust" in raw:
            raise ValueError("case [gust] with [structure]: not supported (the coupled run has no gust)")
        motion = motion_from_dict(raw["motion"], config.chord, config.u_ref, config.pivot, None)
        structure = structure_from_dict(raw["structure"], config, motion)
        config = config.replace(modes=tuple(structure.mode_specs()))
    else:
        motion = motion_from_dict(raw["motion"], config.chord, config.u_ref, config.pivot, config.n_modes)
    run = raw.get("run", {})
    bad = sorted(set(run) - _RUN_KEYS)
    if bad:
        raise ValueError(f"case [run]: unknown keys {bad}; known: {sorted(_RUN_KEYS)}")
    period = getattr(motion, "period", None)
    if "n_steps" in run:
        n_steps = int(run["n_steps"])
    elif "duration" in run:
        n_steps = int(round(float(run["duration"]) / config.dt))
    elif "cycles" in run:
        if period is None:
            raise ValueError("case [run]: cycles needs a periodic motion (harmonic or anderson, and modes, if any, at "
                         "its frequency); give duration")
        n_steps = int(round(float(run["cycles"]) * period / config.dt))
    else:
        raise ValueError("case [run]: give duration, cycles or n_steps")
    if n_steps < 1:
        raise ValueError(f"case [run]: the run has {n_steps} steps; it needs at least one")
    base = base or Path.cwd()
    output = Path(run["output"]) if "output" in run else None
    if output is not None and not output.is_absolute():
        output = base / output
    rec = raw.get("recording", {})
    bad = sorted(set(rec) - _REC_KEYS)
    if bad:
        raise ValueError(f"case [recording]: unknown keys {bad}; known: {sorted(_REC_KEYS)}")
    record_path = Path(rec["path"]) if "path" in rec else None
    if record_path is not None and not record_path.is_absolute():
        record_path = base / record_path
    every = int(rec.get("snapshot_every", 10))
    if every < 1:
        raise ValueError(f"case [recording]: snapshot_every = {every}: must be >= 1")
    gust = None
    if "gust" in raw:
        from .atmosphere.profiles import gust_from_dict

        gust = gust_from_dict(raw["gust"], config.chord, config.u_ref, base)
    return Case(config, motion, n_steps, period, output, record_path, every, text, name, raw, gust, structure)


def load_case(path: str | Path) -> Case:
    """A case from a case file (:func:`parse_case`, paths relative to the file's directory).

    Parameters
    ----------
    path : str or Path
        The case file.

    Returns
    -------
    Case
        The case, named by the file's stem.

    Raises
    ------
    FileNotFoundError
        If there is no such file.
    ValueError
        As :func:`parse_case`.
    """
    path = Path(path)
    if not path.is_file():
        raise FileNotFoundError(f"case file {str(path)!r}: no such file")
    return parse_case(path.read_text(), base=path.parent, name=path.stem)


def demo_case_text() -> str:
    """The text of the demo case shipped with the package (``cases/demo.toml``)."""
    from importlib.resources import files

    return (files("ldvm_cosim") / "cases" / "demo.toml").read_text()
