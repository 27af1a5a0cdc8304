"""Read what an SSP 1.0 system file (``.ssd``) of ``interface/systems/`` sets up.

Parameter values per component and the OSP fixed-step experiment. Used to run the same case in
Python as under libcosim.

Only what the project's own files use is read: ``ssv:Parameter`` values (Real, Integer, Boolean,
String) inside each ``ssd:Component``'s parameter bindings, the ``ssd:DefaultExperiment`` times and
the ``osp:FixedStepAlgorithm`` base step (in the SSP file's time unit: the FMUs' seconds).
"""

from __future__ import annotations

import os
import xml.etree.ElementTree as ET

__all__ = ["NAMESPACES", "component_parameters", "fixed_step_experiment"]

NAMESPACES = {
    "ssd": "http://ssp-standard.org/SSP1/SystemStructureDescription",
    "ssv": "http://ssp-standard.org/SSP1/SystemStructureParameterValues",
    "ssc": "http://ssp-standard.org/SSP1/SystemStructureCommon",
    "osp": "http://opensimulationplatform.com/SSP/OSPAnnotations",
}
_READ = {"Real": float, "Integer": int, "Boolean": lambda s: s.strip().lower() in ("true", "1"), "String": str}


def component_parameters(path: str | os.PathLike) -> dict[str, dict[str, object]]:
    """``{component name: {parameter name: value}}`` of the system file ``path``.

    Parameters
    ----------
    path : str or PathLike
        The ``.ssd`` file.

    Returns
    -------
    dict
        Per component, its parameter values (float, int, bool or str by their SSP type).

    Raises
    ------
    ValueError
        If a parameter does not hold exactly one ssv:Real, ssv:Integer, ssv:Boolean or ssv:String.
    """
    root = ET.parse(path).getroot()
    out: dict[str, dict[str, object]] = {}
    for comp in root.iter(f"{{{NAMESPACES['ssd']}}}Component"):
        values = {}
        for p in comp.iter(f"{{{NAMESPACES['ssv']}}}Parameter"):
            typed = list(p)
            if len(typed) != 1 or typed[0].tag.split("}")[-1] not in _READ:
                raise ValueError(f"{path}: parameter {p.get('name')!r} of {comp.get('name')!r}: expected one "
                                 f"ssv:Real, ssv:Integer, ssv:Boolean or ssv:String")
            values[p.get("name")] = _READ[typed[0].tag.split("}")[-1]](typed[0].get("value"))
        out[comp.get("name")] = values
    return out


def fixed_step_experiment(path: str | os.PathLike) -> tuple[float, float, float]:
    """(start time, stop time, base step) of the system file ``path``'s OSP fixed-step experiment.

    Parameters
    ----------
    path : str or PathLike
        The ``.ssd`` file.

    Returns
    -------
    tuple of float
        In the SSP file's time unit (the FMUs' seconds); the start time defaults to 0.

    Raises
    ------
    ValueError
        If there is no DefaultExperiment with an osp:FixedStepAlgorithm.
    """
    root = ET.parse(path).getroot()
    exp = root.find("ssd:DefaultExperiment", NAMESPACES)
    algo = root.find(".//osp:FixedStepAlgorithm", NAMESPACES)
    if exp is None or algo is None:
        raise ValueError(f"{path}: no DefaultExperiment with an osp:FixedStepAlgorithm")
    return float(exp.get("startTime", "0")), float(exp.get("stopTime")), float(algo.get("baseStepSize"))
