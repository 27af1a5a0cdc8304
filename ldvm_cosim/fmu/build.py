"""Build ``LdvmAero.fmu`` with pythonfmu 0.7.0, then complete and check its modelDescription.

``build_fmu(dest)`` does, in a temporary folder:

1. stages the slave modules ``interface/ldvm_cosim_aero_slave.py`` (the entry module, only an
   import) and ``interface/ldvm_cosim_aero_impl.py`` (the slave class) and (``bundle_package=True``, the
   default) a clean copy of the ``ldvm_cosim`` package source, which goes into the FMU's
   ``resources/`` next to the slave. pythonfmu puts ``resources/`` at the head of the host's
   ``sys.path`` before importing the slave, so the bundled copy is the one used, unless the host
   process has imported ``ldvm_cosim`` already (then that copy is used; the slave logs which).
   numpy, scipy, numba (and mcap/protobuf for recording) always come from the host's environment;
2. runs pythonfmu's builder (which embeds pythonfmu itself and the export binaries for linux64
   and win64);
3. replaces the modelDescription.xml by the completed one (:mod:`.model_description`), adds
   ``resources/ldvm_cosim_fmu.json`` (what was bundled) and ``documentation/``;
4. optionally (``validate=True``) runs :func:`ldvm_cosim.fmu.validate.validate_fmu`.

The slave module comes from the source tree (``interface/``); building needs a checkout, running
the FMU does not.
"""

from __future__ import annotations

import hashlib
import json
import os
import shutil
import sys
import tempfile
import zipfile
from pathlib import Path

from .. import __version__
from .model_description import CAPABILITIES, complete

__all__ = ["build_fmu", "DEFAULT_FMU_PATH", "MODEL_IDENTIFIER", "SLAVE_MODULE", "IMPL_MODULE", "interface_dir"]

MODEL_IDENTIFIER = "LdvmAero"
SLAVE_MODULE = "ldvm_cosim_aero_slave"      # executed by pythonfmu for every instance: only an import
IMPL_MODULE = "ldvm_cosim_aero_impl"        # the slave class, imported once per process
PACKAGE_DIR = Path(__file__).resolve().parents[1]
BUILD_INFO = "ldvm_cosim_fmu.json"


def interface_dir() -> Path:
    """The source tree's ``interface/`` folder (slave module, documentation, SSP systems)."""
    return PACKAGE_DIR.parent / "interface"


DEFAULT_FMU_PATH = interface_dir() / "build" / f"{MODEL_IDENTIFIER}.fmu"

_IGNORE = shutil.ignore_patterns("__pycache__", "*.pyc", "*.pyo", "*.so", "*.nbi", "*.nbc", ".*")


def build_fmu(
    dest: str | os.PathLike | None = None,
    *,
    bundle_package: bool = True,
    slave_script: str | os.PathLike | None = None,
    validate: bool = False,
) -> Path:
    """Build the FMU and return its path (``dest`` default: ``interface/build/LdvmAero.fmu``).

    ``dest`` may be a file name ending in ``.fmu`` or an existing folder. Raises ``FileNotFoundError``
    if the slave module is missing and ``ValueError`` if the result does not validate (with
    ``validate=True``).
    """
    from pythonfmu.builder import FmuBuilder

    script = Path(slave_script) if slave_script is not None else interface_dir() / f"{SLAVE_MODULE}.py"
    if not script.is_file():
        raise FileNotFoundError(f"build_fmu: the slave module {script} does not exist (building needs the "
                                f"source tree's interface/ folder)")
    dest = Path(dest) if dest is not None else DEFAULT_FMU_PATH
    if dest.is_dir():
        dest = dest / f"{MODEL_IDENTIFIER}.fmu"
    if dest.suffix != ".fmu":
        raise ValueError(f"build_fmu: dest = {str(dest)!r}: give a file name ending in .fmu or a folder")
    dest.parent.mkdir(parents=True, exist_ok=True)

    with tempfile.TemporaryDirectory(prefix="ldvm_fmu_") as tmp:
        tmp = Path(tmp)
        stage = tmp / "stage"
        stage.mkdir()
        staged_script = stage / f"{SLAVE_MODULE}.py"
        shutil.copy2(script, staged_script)
        impl = script.with_name(f"{IMPL_MODULE}.py")
        if not impl.is_file():
            raise FileNotFoundError(f"build_fmu: the slave implementation {impl} does not exist")
        shutil.copy2(impl, stage / impl.name)
        project_files = [stage / impl.name]
        if bundle_package:
            shutil.copytree(PACKAGE_DIR, stage / "ldvm_cosim", ignore=_IGNORE)
            project_files.append(stage / "ldvm_cosim")
        docs = _stage_documentation(tmp / "documentation")
        raw = tmp / f"{MODEL_IDENTIFIER}-raw.fmu"
        with _isolated_import_state():
            FmuBuilder.build_FMU(
                staged_script,
                dest=raw,
                project_files=project_files,
                documentation_folder=docs,
                **{k: v == "true" for k, v in CAPABILITIES.items()
                   if k in ("needsExecutionTool", "canHandleVariableCommunicationStepSize", "canInterpolateInputs",
                            "canBeInstantiatedOnlyOncePerProcess", "canGetAndSetFMUstate", "canSerializeFMUstate")},
            )
        partial = dest.with_name(dest.name + ".part")
        _finish(raw, partial, bundle_package)
        os.replace(partial, dest)

    if validate:
        from .validate import validate_fmu

        problems = validate_fmu(dest)
        if problems:
            raise ValueError(f"build_fmu: {dest} does not validate:\n- " + "\n- ".join(problems))
    return dest


def _stage_documentation(folder: Path) -> Path:
    """documentation/: index.html pointing at the Markdown files of interface/."""
    folder.mkdir()
    names = []
    for name in ("README.md", "VARIABLES.md"):
        src = interface_dir() / name
        if src.is_file():
            shutil.copy2(src, folder / name)
            names.append(name)
    links = "".join(f'<li><a href="{n}">{n}</a></li>' for n in names)
    (folder / "index.html").write_text(
        "<!DOCTYPE html><html><head><meta charset='utf-8'><title>LdvmAero</title></head><body>"
        f"<h1>LdvmAero {__version__}</h1><p>LDVM unsteady aerofoil with a trailing-edge flap "
        f"(ldvm-cosim), FMI 2.0 co-simulation.</p><ul>{links}</ul></body></html>\n",
        encoding="utf-8",
    )
    return folder


class _isolated_import_state:
    """pythonfmu's builder imports the slave module and leaves it (and its folder) in sys.modules and
    sys.path; undo that, so that an FMU loaded later by this process imports its own copy."""

    def __enter__(self):
        self._path = list(sys.path)
        self._had = {m for m in (SLAVE_MODULE, IMPL_MODULE) if m in sys.modules}
        return self

    def __exit__(self, *exc):
        sys.path[:] = self._path
        for m in (SLAVE_MODULE, IMPL_MODULE):
            if m not in self._had:
                sys.modules.pop(m, None)
        return False


def _finish(raw: Path, out: Path, bundled: bool) -> None:
    """Copy ``raw`` to ``out`` with the completed modelDescription and the build information."""
    with zipfile.ZipFile(raw) as zin:
        entries = [(info, zin.read(info.filename)) for info in zin.infolist() if not info.is_dir()]
    digest = hashlib.sha256()
    for info, data in sorted(entries, key=lambda e: e[0].filename):
        if info.filename.startswith("resources/"):
            digest.update(info.filename.encode() + b"\0" + data)
    content_digest = digest.hexdigest()
    md = next(data for zi, data in entries if zi.filename == "modelDescription.xml")
    info = {
        "ldvm_cosim": __version__,
        "bundled_package": bundled,
        "slave_module": SLAVE_MODULE,
        "model_identifier": MODEL_IDENTIFIER,
        "resources_sha256": content_digest,
        "built_with_python": sys.version.split()[0],
    }
    with zipfile.ZipFile(out, "w", compression=zipfile.ZIP_DEFLATED) as zout:
        zout.writestr("modelDescription.xml", complete(md, content_digest=content_digest, version=__version__))
        for zi, data in entries:
            if zi.filename != "modelDescription.xml":
                zout.writestr(zi.filename, data)
        zout.writestr(f"resources/{BUILD_INFO}", json.dumps(info, indent=2) + "\n")
