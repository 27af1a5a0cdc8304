"""Complete the modelDescription.xml that pythonfmu 0.7.0 writes.

pythonfmu 0.7.0 writes the variables (name, value reference, causality, variability, initial,
description, start) and ``<ModelStructure><Outputs>``, but no units, no ``<InitialUnknowns>`` and
no dependencies, so ``fmpy validate`` fails. :func:`complete` adds, from the variable table
(:mod:`ldvm_cosim.fmu.aero.variables`):

* ``<UnitDefinitions>`` (SI base-unit exponents, degree display units for angles) and the
  ``unit`` / ``displayUnit`` / ``quantity`` attributes of every Real;
* ``<ModelStructure>`` with every output in ``<Outputs>`` and ``<InitialUnknowns>``, each with
  ``dependencies=""``: an output changes only in ``doStep`` (no direct feedthrough from the inputs
  at the same instant, hence no algebraic loop), and its initial value (zero) depends on nothing;
* a GUID derived from the content (same sources and table, same GUID), the package version, and
  the co-simulation capability flags (state get/set and serialisation on, variable step size on).

It also checks that pythonfmu's variables are exactly the table's, in order (value references are
the table's indices), and raises ``ValueError`` otherwise.
"""

from __future__ import annotations

import hashlib
import uuid
import xml.etree.ElementTree as ET
from xml.dom.minidom import parseString

from .aero.variables import DISPLAY_UNITS, UNITS, VARIABLES

__all__ = ["complete", "CAPABILITIES"]

CAPABILITIES = {
    "needsExecutionTool": "true",            # a Python interpreter with numpy/scipy/numba
    "canHandleVariableCommunicationStepSize": "true",
    "canInterpolateInputs": "false",
    "canBeInstantiatedOnlyOncePerProcess": "false",
    "canGetAndSetFMUstate": "true",
    "canSerializeFMUstate": "true",
    "canNotUseMemoryManagementFunctions": "true",
    "providesDirectionalDerivative": "false",
}

# FMI 2.0 order of the children of <fmiModelDescription>
_ORDER = ("ModelExchange", "CoSimulation", "UnitDefinitions", "TypeDefinitions", "LogCategories",
          "DefaultExperiment", "VendorAnnotations", "ModelVariables", "ModelStructure")


def complete(xml_bytes: bytes, *, content_digest: str = "", version: str | None = None,
             variables=None, initial_dependencies: dict | None = None) -> bytes:
    """The completed modelDescription.xml (UTF-8 bytes) for pythonfmu's ``xml_bytes``.

    The GUID is deterministic: from the table, the digest, and the XML without the GUID and the date.

    Parameters
    ----------
    xml_bytes : bytes
        pythonfmu's modelDescription.xml.
    content_digest : str, optional
        E.g. a hash of the FMU's resources; it enters the GUID, so that FMUs that differ in what they
        run differ in GUID.
    version : str, optional
        The package version to set.
    variables : sequence, optional
        The variable table (default the aerofoil's).
    initial_dependencies : dict, optional
        Output name -> names of the parameters its initial value depends on (default none: every
        initial value is fixed, ``dependencies=""``).

    Returns
    -------
    bytes
        The completed, pretty-printed XML.

    Raises
    ------
    ValueError
        If it is not an FMI 2.0 modelDescription with ``<CoSimulation>``, if pythonfmu's variables are
        not exactly the table's in order, a unit is not in ``UNITS``, or ``initial_dependencies`` names
        a variable that is not an output.
    """
    variables = VARIABLES if variables is None else tuple(variables)
    root = ET.fromstring(xml_bytes)
    for element in root.iter():  # drop pythonfmu's pretty-printing whitespace
        if element.text is not None and not element.text.strip():
            element.text = None
        if element.tail is not None and not element.tail.strip():
            element.tail = None
    if root.tag != "fmiModelDescription" or root.get("fmiVersion") != "2.0":
        raise ValueError("complete: not an FMI 2.0 modelDescription")
    if version is not None:
        root.set("version", version)
    cs = root.find("CoSimulation")
    if cs is None:
        raise ValueError("complete: no <CoSimulation> element")
    for key, value in CAPABILITIES.items():
        cs.set(key, value)

    _complete_variables(root, variables)
    _replace(root, "UnitDefinitions", _unit_definitions(variables))
    _replace(root, "ModelStructure", _model_structure(variables, initial_dependencies or {}))
    _reorder(root)
    # deterministic GUID: the table, the digest, and the XML without the GUID and the date
    date = root.get("generationDateAndTime")
    root.set("guid", "")
    root.attrib.pop("generationDateAndTime", None)
    canonical = ET.tostring(root, encoding="utf-8") + content_digest.encode()
    root.set("guid", "{%s}" % uuid.UUID(hashlib.sha256(canonical).hexdigest()[:32], version=5))
    if date:
        root.set("generationDateAndTime", date)
    text = ET.tostring(root, encoding="utf-8", xml_declaration=False)
    return parseString(text).toprettyxml(indent="  ", encoding="UTF-8")


def _complete_variables(root: ET.Element, variables) -> None:
    """Set every ScalarVariable's attributes from the table (causality, variability, initial, start, units).

    Raises ``ValueError`` unless pythonfmu's variables are the table's, in order, with value
    reference = index and the table's types.
    """
    mv = root.find("ModelVariables")
    svs = [] if mv is None else list(mv.findall("ScalarVariable"))
    names = [sv.get("name") for sv in svs]
    expected = [v.name for v in variables]
    if names != expected:
        raise ValueError(f"complete: the slave's variables {names} are not the table's {expected}")
    for vr, (sv, var) in enumerate(zip(svs, variables)):
        if sv.get("valueReference") != str(vr):
            raise ValueError(f"complete: {var.name} has valueReference {sv.get('valueReference')}, expected {vr}")
        sv.set("causality", var.causality)
        sv.set("variability", var.variability)
        sv.set("description", var.description)
        if var.causality == "output":
            sv.set("initial", "calculated")
        elif var.causality == "parameter":
            sv.set("initial", "exact")
        elif "initial" in sv.attrib:
            del sv.attrib["initial"]
        typed = sv.find(var.type)
        if typed is None:
            raise ValueError(f"complete: {var.name} is not a {var.type} in the slave")
        if var.causality == "output":
            typed.attrib.pop("start", None)
        else:
            typed.set("start", _start_text(var))
        if var.type == "Real":
            if var.quantity:
                typed.set("quantity", var.quantity)
            if var.unit:
                typed.set("unit", var.unit)
            if var.display_unit:
                typed.set("displayUnit", var.display_unit)


def _start_text(var) -> str:
    """The ``start`` attribute's text of ``var`` (``repr`` of a Real, ``true``/``false`` of a Boolean)."""
    if var.type == "Real":
        return repr(float(var.start))
    if var.type == "Boolean":
        return "true" if var.start else "false"
    return str(var.start)


def _unit_definitions(variables) -> ET.Element:
    """``<UnitDefinitions>`` of the units used: SI base-unit exponents and the display units.

    ``ValueError`` on a unit not in ``UNITS``.
    """
    used = {v.unit for v in variables if v.unit}
    unknown = used - set(UNITS)
    if unknown:
        raise ValueError(f"complete: units {sorted(unknown)} are not in UNITS")
    defs = ET.Element("UnitDefinitions")
    for name in sorted(used):
        unit = ET.SubElement(defs, "Unit", name=name)
        ET.SubElement(unit, "BaseUnit", {k: str(e) for k, e in UNITS[name].items()})
        for display, factor in DISPLAY_UNITS.get(name, {}).items():
            ET.SubElement(unit, "DisplayUnit", name=display, factor=repr(factor))
    return defs


def _model_structure(variables, initial_dependencies: dict) -> ET.Element:
    """``<ModelStructure>``: every output in ``<Outputs>`` and ``<InitialUnknowns>``.

    Outputs have no dependencies; initial unknowns those of ``initial_dependencies``
    (``ValueError`` if it names a variable that is not an output).
    """
    ms = ET.Element("ModelStructure")
    outputs = ET.SubElement(ms, "Outputs")
    initial = ET.SubElement(ms, "InitialUnknowns")
    position = {v.name: str(i + 1) for i, v in enumerate(variables)}  # 1-based position in ModelVariables
    unknown = sorted(set(initial_dependencies) - {v.name for v in variables if v.causality == "output"})
    if unknown:
        raise ValueError(f"complete: initial_dependencies names {unknown}, which are not outputs")
    for var in variables:
        if var.causality == "output":
            index = position[var.name]
            ET.SubElement(outputs, "Unknown", index=index, dependencies="")
            on = " ".join(position[n] for n in initial_dependencies.get(var.name, ()))
            ET.SubElement(initial, "Unknown", index=index, dependencies=on)
    return ms


def _replace(root: ET.Element, tag: str, new: ET.Element) -> None:
    """Replace the child ``tag`` of ``root`` by ``new`` (appended)."""
    old = root.find(tag)
    if old is not None:
        root.remove(old)
    root.append(new)


def _reorder(root: ET.Element) -> None:
    """Put the children of ``root`` in the FMI 2.0 order (``_ORDER``)."""
    children = list(root)
    for child in children:
        root.remove(child)
    rank = {tag: i for i, tag in enumerate(_ORDER)}
    for child in sorted(children, key=lambda c: rank.get(c.tag, len(_ORDER))):
        root.append(child)
