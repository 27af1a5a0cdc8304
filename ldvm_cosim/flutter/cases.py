"""Flutter case files and options: a :class:`~.study.FlutterStudy` from TOML or from a dict.

The parsing is kept apart from the runs so that a bad key or value is reported, naming it, before
anything is computed; the command line goes through :func:`study_from_dict` too, with its options
as overrides.

Case files (TOML)::

    [section]              # SectionParameters fields; kappa = 1/mu may replace mu
    mu = 20.0
    a = -0.3               # semichords from mid-chord (pivot x_p/c = (1 + a)/2)
    x_alpha = 0.05
    r_alpha2 = 0.25
    omega_h = 1.0          # omega_h / omega_alpha
    # c, x_beta, r_beta2, omega_beta (omega_beta / omega_alpha) for a flap; zeta_h, zeta_alpha, zeta_beta

    [springs.alpha]        # optional, per DOF (h, alpha, beta): cubic stiffening and freeplay
    cubic = 0.0
    freeplay = 0.0

    [flutter]              # any FlutterStudy field (method, master, k_dt, periods, lesp_crit, ...);
    method = "time-domain" # angles as *_deg keys: alpha0_deg, lco_alpha0_deg
    lesp_crit = 0.11
    lco_speeds = [0.934]

    [solver]               # SolverConfig options of the aerofoil (n_nodes, scheme, ...), not pivot/hinge
"""

from __future__ import annotations

import math
import sys
from dataclasses import fields
from pathlib import Path

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover
    import tomli as tomllib

from ..structure.parameters import SectionParameters
from ..structure.section import Spring
from .study import DOFS, FlutterStudy

__all__ = ["load_study", "study_from_dict", "section_from_dict", "springs_from_dict"]

_SECTION_KEYS = {f.name for f in fields(SectionParameters)} | {"kappa"}


def section_from_dict(d: dict) -> SectionParameters:
    """SectionParameters from a dict (case file ``[section]`` or options).

    Parameters
    ----------
    d : dict
        The section parameters (:class:`~ldvm_cosim.structure.parameters.SectionParameters` fields);
        ``kappa`` (= 1/μ, > 0) may replace ``mu``. None values are ignored.

    Returns
    -------
    SectionParameters
        The section, every value converted to float.

    Raises
    ------
    ValueError
        On an unknown key, both ``mu`` and ``kappa``, a ``kappa`` that is not > 0, a missing required
        parameter (mu, a, x_alpha, r_alpha2, omega_h; the message names the options), flap parameters
        without the hinge position ``c``, or a value that is not a number.
    """
    d = {k: v for k, v in d.items() if v is not None}
    unknown = sorted(set(d) - _SECTION_KEYS)
    if unknown:
        raise ValueError(f"section: unknown parameters {unknown}; known: {sorted(_SECTION_KEYS)}")
    if "kappa" in d:
        if "mu" in d:
            raise ValueError("section: give mu or kappa (= 1/mu), not both")
        kappa = float(d.pop("kappa"))
        if not (math.isfinite(kappa) and kappa > 0):
            raise ValueError(f"section: kappa = {kappa!r}: must be > 0")
        d["mu"] = 1.0 / kappa
    missing = [k for k in ("mu", "a", "x_alpha", "r_alpha2", "omega_h") if k not in d]
    if missing:
        options = ", ".join("--" + m.replace("_", "-") for m in missing)
        raise ValueError(f"section: missing {', '.join(missing)} (options {options})")
    flap = [k for k in ("r_beta2", "omega_beta") if k in d]
    if flap and "c" not in d:
        raise ValueError(f"section: {', '.join(flap)} given without the hinge position c")
    values = {}
    for k, v in d.items():
        try:
            values[k] = float(v)
        except (TypeError, ValueError):
            raise ValueError(f"section: {k} = {v!r}: not a number") from None
    return SectionParameters(**values)


def springs_from_dict(d: dict | None, ndof: int) -> dict | None:
    """The ``[springs.*]`` tables as :class:`~ldvm_cosim.structure.section.Spring` per degree of freedom.

    Parameters
    ----------
    d : dict or None
        ``{dof: {"cubic": ..., "freeplay": ...}}`` with dof one of the section's degrees of freedom.
    ndof : int
        The section's number of degrees of freedom (2 or 3).

    Returns
    -------
    dict or None
        ``{dof: Spring}``; None when no springs are given.

    Raises
    ------
    ValueError
        On a degree of freedom the section does not have, a value that is not a table, or a key other
        than ``cubic`` and ``freeplay``.
    """
    if not d:
        return None
    out = {}
    for name, spec in d.items():
        if name not in DOFS[:ndof]:
            raise ValueError(f"springs: unknown degree of freedom {name!r}; this section has {list(DOFS[:ndof])}")
        if not isinstance(spec, dict):
            raise ValueError(f"springs.{name} = {spec!r}: give a table with cubic and/or freeplay")
        bad = sorted(set(spec) - {"cubic", "freeplay"})
        if bad:
            raise ValueError(f"springs.{name}: unknown keys {bad}; known: ['cubic', 'freeplay']")
        out[name] = Spring(**{k: float(v) for k, v in spec.items()})
    return out


def load_study(path: str | Path, **overrides) -> FlutterStudy:
    """A :class:`FlutterStudy` from a TOML case file (see the module docstring), with overrides.

    Parameters
    ----------
    path : str or Path
        The case file; relative ``record`` and ``plot_dir`` paths in it are taken from its directory.
    **overrides
        As for :func:`study_from_dict`.

    Returns
    -------
    FlutterStudy
        The study, validated.

    Raises
    ------
    FileNotFoundError
        If ``path`` is not a file.
    ValueError
        If the file is not valid TOML, or as for :func:`study_from_dict`.
    """
    path = Path(path)
    if not path.is_file():
        raise FileNotFoundError(f"case file {str(path)!r}: no such file")
    try:
        raw = tomllib.loads(path.read_text())
    except tomllib.TOMLDecodeError as exc:
        raise ValueError(f"case file {str(path)!r}: not valid TOML ({exc})") from None
    return study_from_dict(raw, base=path.parent, **overrides)


def study_from_dict(raw: dict, base: Path | None = None, section_overrides: dict | None = None,
                    spring_overrides: dict | None = None, **overrides) -> FlutterStudy:
    """A checked :class:`~.study.FlutterStudy` from a parsed case file and overrides.

    Angles in ``[flutter]`` are given as ``*_deg`` keys (``alpha0_deg``, ``lco_alpha0_deg``, degrees)
    and converted to radians.

    Parameters
    ----------
    raw : dict
        The case file's tables (``section``, ``springs``, ``flutter``, ``solver``; see the module docstring).
    base : Path, optional
        Directory that relative ``record`` and ``plot_dir`` paths of the file are taken from.
    section_overrides : dict, optional
        Section parameters that replace the file's (None values are ignored).
    spring_overrides : dict, optional
        ``{(dof, "cubic" | "freeplay"): value}`` replacing that spring coefficient.
    **overrides
        :class:`~.study.FlutterStudy` fields (None values are ignored); a path given here is used as is.

    Returns
    -------
    FlutterStudy
        The study, validated.

    Raises
    ------
    ValueError
        On an unknown table or key, a spring for a degree of freedom the section does not have,
        ``pivot`` or ``hinge`` in ``[solver]`` (they come from the section's a and c), or a study that
        fails :meth:`~.study.FlutterStudy.validate`.
    """
    unknown = sorted(set(raw) - {"section", "springs", "flutter", "solver"})
    if unknown:
        raise ValueError(f"case file: unknown sections {unknown}; known: ['flutter', 'section', 'solver', 'springs']")
    sec = dict(raw.get("section", {}))
    sec.update({k: v for k, v in (section_overrides or {}).items() if v is not None})
    params = section_from_dict(sec)
    springs = springs_from_dict(raw.get("springs"), params.ndof) or {}
    for (dof, key), v in (spring_overrides or {}).items():
        if v is None:
            continue
        if dof not in DOFS[: params.ndof]:
            raise ValueError(f"--{key} {dof}: this section has no {dof} degree of freedom")
        old = springs.get(dof, Spring())
        springs[dof] = Spring(**{**{"cubic": old.cubic, "freeplay": old.freeplay}, key: float(v)})
    opts = dict(raw.get("flutter", {}))
    for key in ("alpha0", "lco_alpha0"):
        if f"{key}_deg" in opts:
            opts[key] = math.radians(float(opts.pop(f"{key}_deg")))
    opts.update({k: v for k, v in overrides.items() if v is not None})
    known = {f.name for f in fields(FlutterStudy)} - {"params", "springs", "solver_options"}
    bad = sorted(set(opts) - known)
    if bad:
        raise ValueError(f"case [flutter]: unknown keys {bad}; known: {sorted(known)}")
    for key in ("record", "plot_dir"):
        if opts.get(key) is not None:
            p = Path(opts[key])
            opts[key] = p if p.is_absolute() or base is None or key in overrides else base / p
    if opts.get("bracket") is not None:
        opts["bracket"] = tuple(float(x) for x in opts["bracket"])
    if opts.get("response_factors") is not None:
        v = opts["response_factors"]
        opts["response_factors"] = tuple(float(x) for x in (v if isinstance(v, (list, tuple)) else [v]))
    if opts.get("lco_speeds") is not None:
        v = opts["lco_speeds"]
        opts["lco_speeds"] = [float(x) for x in (v if isinstance(v, (list, tuple)) else [v])]
    solver = dict(raw.get("solver", {}))
    for k in ("pivot", "hinge"):
        if k in solver:
            raise ValueError(f"case [solver]: {k} comes from the section (a, c); remove it")
    study = FlutterStudy(params=params, springs=springs or None, solver_options=solver, **opts)
    study.validate()
    return study
