"""Optional: build ``LdvmAero3.fmu``, the FMI 3.0 co-simulation variant, with pythonfmu3.

The same adapter, variables and FMU state as the FMI 2.0 FMU (:mod:`.build`); the slave is
``interface/ldvm_cosim_aero_fmi3_slave.py``. pythonfmu3 writes units and the ModelStructure itself;
:func:`build_fmu3` only adds ``dependencies=""`` to every output (no direct feedthrough, as in the
FMI 2.0 FMU), sets the capability flags and the package version, and bundles the ``ldvm_cosim``
source into ``resources/`` as the FMI 2.0 build does. FMI 2.0 remains the supported interface.
"""

from __future__ import annotations

import os
import shutil
import sys
import tempfile
import xml.etree.ElementTree as ET
import zipfile
from pathlib import Path
from xml.dom.minidom import parseString

from .. import __version__
from .build import IGNORE_PATTERNS, PACKAGE_DIR, interface_dir

__all__ = ["build_fmu3", "MODEL_IDENTIFIER3", "SLAVE_MODULE3"]

MODEL_IDENTIFIER3 = "LdvmAero3"
SLAVE_MODULE3 = "ldvm_cosim_aero_fmi3_slave"

_FLAGS = {
    "canGetAndSetFMUState": "true",
    "canSerializeFMUState": "true",
    "canHandleVariableCommunicationStepSize": "true",
    "needsExecutionTool": "true",
    "canBeInstantiatedOnlyOncePerProcess": "false",
}


def build_fmu3(dest: str | os.PathLike, *, bundle_package: bool = True) -> Path:
    """Build the FMI 3.0 FMU at ``dest`` (a ``.fmu`` file name) and return its path.

    Parameters
    ----------
    dest : str or PathLike
        The FMU's file name, ending in ``.fmu``.
    bundle_package : bool, optional
        Bundle the ``ldvm_cosim`` source into ``resources/``, as the FMI 2.0 build does.

    Returns
    -------
    Path
        ``dest``.

    Raises
    ------
    ValueError
        If ``dest`` does not end in ``.fmu``.
    FileNotFoundError
        If the slave module ``interface/ldvm_cosim_aero_fmi3_slave.py`` does not exist.
    """
    from pythonfmu3.builder import FmuBuilder

    dest = Path(dest)
    if dest.suffix != ".fmu":
        raise ValueError(f"build_fmu3: dest = {str(dest)!r}: give a file name ending in .fmu")
    script = interface_dir() / f"{SLAVE_MODULE3}.py"
    if not script.is_file():
        raise FileNotFoundError(f"build_fmu3: the slave module {script} does not exist")
    dest.parent.mkdir(parents=True, exist_ok=True)
    with tempfile.TemporaryDirectory(prefix="ldvm_fmu3_") as tmp:
        tmp = Path(tmp)
        stage = tmp / "stage"
        stage.mkdir()
        shutil.copy2(script, stage / script.name)
        project_files = []
        if bundle_package:
            shutil.copytree(PACKAGE_DIR, stage / "ldvm_cosim", ignore=IGNORE_PATTERNS)
            project_files.append(stage / "ldvm_cosim")
        out = tmp / "out"
        saved_path, had = list(sys.path), SLAVE_MODULE3 in sys.modules
        try:
            FmuBuilder.build_FMU(stage / script.name, dest=out, project_files=project_files,
                                 canGetAndSetFMUState=True, canSerializeFMUState=True)
        finally:
            sys.path[:] = saved_path
            if not had:
                sys.modules.pop(SLAVE_MODULE3, None)
        raw = out / f"{MODEL_IDENTIFIER3}.fmu"
        partial = dest.with_name(dest.name + ".part")
        with zipfile.ZipFile(raw) as zin, zipfile.ZipFile(partial, "w", compression=zipfile.ZIP_DEFLATED) as zout:
            for info in zin.infolist():
                if info.is_dir():
                    continue
                data = zin.read(info.filename)
                if info.filename == "modelDescription.xml":
                    data = _complete3(data)
                zout.writestr(info.filename, data)
        os.replace(partial, dest)
    return dest


def _complete3(xml_bytes: bytes) -> bytes:
    """pythonfmu3's modelDescription with the capability flags, the version and no output dependencies.

    Sets ``dependencies=""`` on every output and initial unknown (no direct feedthrough), the
    capability flags and the package version, and pretty-prints the result.
    """
    root = ET.fromstring(xml_bytes)
    for element in root.iter():
        if element.text is not None and not element.text.strip():
            element.text = None
        if element.tail is not None and not element.tail.strip():
            element.tail = None
    root.set("version", __version__)
    cs = root.find("CoSimulation")
    for key, value in _FLAGS.items():
        cs.set(key, value)
    for tag in ("Output", "InitialUnknown"):
        for unknown in root.find("ModelStructure").findall(tag):
            unknown.set("dependencies", "")
    return parseString(ET.tostring(root, encoding="utf-8")).toprettyxml(indent="  ", encoding="UTF-8")
