"""Build the project's FMUs with pythonfmu 0.7.0, then complete and check their modelDescription.

Two models (:data:`MODELS`): ``"aero"`` — ``LdvmAero.fmu``, the LDVM aerofoil (the default) — and
``"section"`` — ``LdvmSection.fmu``, the typical section. ``build_fmu(dest, model=...)`` does, in a
temporary folder:

1. stages the slave modules ``interface/<slave>.py`` (the entry module, only an import; for the
   aerofoil ``ldvm_cosim_aero_slave``) and ``interface/<impl>.py`` (the slave class;
   ``ldvm_cosim_aero_impl``) and (``bundle_package=True``, the
   default) a clean copy of the ``ldvm_cosim`` package source, which goes into the FMU's
   ``resources/`` next to the slave. pythonfmu puts ``resources/`` at the head of the host's
   ``sys.path`` before importing the slave, so the bundled copy is the one used, unless the host
   process has imported ``ldvm_cosim`` already (then that copy is used; the slave logs which).
   numpy, scipy, numba (and mcap/protobuf for recording) always come from the host's environment;
2. runs pythonfmu's builder (which embeds pythonfmu itself and the export binaries for linux64
   and win64);
3. replaces the modelDescription.xml by the completed one (:mod:`.model_description`, from the
   model's variable table), adds
   ``resources/ldvm_cosim_fmu.json`` (what was bundled) and ``documentation/``;
4. optionally (``validate=True``) runs :func:`ldvm_cosim.fmu.validate.validate_fmu`.

The slave module comes from the source tree (``interface/``); building needs a checkout, running
the FMU does not.
"""

from __future__ import annotations

import hashlib
import importlib
import json
import os
import shutil
import sys
import tempfile
import zipfile
from dataclasses import dataclass
from pathlib import Path

from .. import __version__
from .model_description import CAPABILITIES, complete

__all__ = ["build_fmu", "DEFAULT_FMU_PATH", "MODEL_IDENTIFIER", "SLAVE_MODULE", "IMPL_MODULE", "interface_dir",
           "FmuModel", "MODELS", "default_fmu_path"]


@dataclass(frozen=True)
class FmuModel:
    """What distinguishes one of the project's FMUs in the build.

    ``slave_module`` is executed by pythonfmu for every instance (only an import);
    ``impl_module`` holds the slave class, imported once per process; both live in
    ``interface/`` and have names unique to the project. ``variables`` names the module with the
    variable table (``VARIABLES``) and, optionally, ``INITIAL_DEPENDENCIES`` (output -> the
    parameters its initial value depends on).
    """

    key: str
    identifier: str
    slave_module: str
    impl_module: str
    variables: str
    summary: str

    def table(self):
        module = importlib.import_module(self.variables)
        return module.VARIABLES, getattr(module, "INITIAL_DEPENDENCIES", {})


MODELS = {
    "aero": FmuModel("aero", "LdvmAero", "ldvm_cosim_aero_slave", "ldvm_cosim_aero_impl", "ldvm_cosim.fmu.variables",
                     "LDVM unsteady aerofoil with a trailing-edge flap (ldvm-cosim), FMI 2.0 co-simulation."),
    "section": FmuModel("section", "LdvmSection", "ldvm_cosim_section_slave", "ldvm_cosim_section_impl",
                        "ldvm_cosim.fmu.section_variables",
                        "Typical section (plunge, pitch, flap) for the LDVM aerofoil (ldvm-cosim), FMI 2.0 "
                        "co-simulation."),
}

MODEL_IDENTIFIER = MODELS["aero"].identifier
SLAVE_MODULE = MODELS["aero"].slave_module    # executed by pythonfmu for every instance: only an import
IMPL_MODULE = MODELS["aero"].impl_module      # the slave class, imported once per process
PACKAGE_DIR = Path(__file__).resolve().parents[1]
BUILD_INFO = "ldvm_cosim_fmu.json"


def interface_dir() -> Path:
    """The source tree's ``interface/`` folder (slave module, documentation, SSP systems)."""
    return PACKAGE_DIR.parent / "interface"


def default_fmu_path(model: str = "aero") -> Path:
    """``interface/build/<identifier>.fmu`` for the model ``"aero"`` or ``"section"``."""
    return interface_dir() / "build" / f"{_model(model).identifier}.fmu"


def _model(model) -> FmuModel:
    if isinstance(model, FmuModel):
        return model
    try:
        return MODELS[model]
    except KeyError:
        raise ValueError(f"build_fmu: model = {model!r}: must be one of {sorted(MODELS)}") from None


DEFAULT_FMU_PATH = default_fmu_path("aero")

_IGNORE = shutil.ignore_patterns("__pycache__", "*.pyc", "*.pyo", "*.so", "*.nbi", "*.nbc", ".*")


def build_fmu(
    dest: str | os.PathLike | None = None,
    *,
    model: str = "aero",
    bundle_package: bool = True,
    slave_script: str | os.PathLike | None = None,
    validate: bool = False,
) -> Path:
    """Build the FMU of ``model`` ("aero", the default, or "section") and return its path (``dest``
    default: ``interface/build/LdvmAero.fmu`` or ``interface/build/LdvmSection.fmu``).

    ``dest`` may be a file name ending in ``.fmu`` or an existing folder. Raises ``FileNotFoundError``
    if the slave module is missing and ``ValueError`` if the result does not validate (with
    ``validate=True``) or the model is unknown.
    """
    from pythonfmu.builder import FmuBuilder

    spec = _model(model)
    script = Path(slave_script) if slave_script is not None else interface_dir() / f"{spec.slave_module}.py"
    if not script.is_file():
        raise FileNotFoundError(f"build_fmu: the slave module {script} does not exist (building needs the "
                                f"source tree's interface/ folder)")
    dest = Path(dest) if dest is not None else default_fmu_path(spec.key)
    if dest.is_dir():
        dest = dest / f"{spec.identifier}.fmu"
    if dest.suffix != ".fmu":
        raise ValueError(f"build_fmu: dest = {str(dest)!r}: give a file name ending in .fmu or a folder")
    dest.parent.mkdir(parents=True, exist_ok=True)

    with tempfile.TemporaryDirectory(prefix="ldvm_fmu_") as tmp:
        tmp = Path(tmp)
        stage = tmp / "stage"
        stage.mkdir()
        staged_script = stage / f"{spec.slave_module}.py"
        shutil.copy2(script, staged_script)
        impl = script.with_name(f"{spec.impl_module}.py")
        if not impl.is_file():
            raise FileNotFoundError(f"build_fmu: the slave implementation {impl} does not exist")
        shutil.copy2(impl, stage / impl.name)
        project_files = [stage / impl.name]
        if bundle_package:
            shutil.copytree(PACKAGE_DIR, stage / "ldvm_cosim", ignore=_IGNORE)
            project_files.append(stage / "ldvm_cosim")
        docs = _stage_documentation(tmp / "documentation", spec)
        raw = tmp / f"{spec.identifier}-raw.fmu"
        with _isolated_import_state((spec.slave_module, spec.impl_module)):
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
        _finish(raw, partial, bundle_package, spec)
        os.replace(partial, dest)

    if validate:
        from .validate import validate_fmu

        problems = validate_fmu(dest)
        if problems:
            raise ValueError(f"build_fmu: {dest} does not validate:\n- " + "\n- ".join(problems))
    return dest


def _stage_documentation(folder: Path, spec: FmuModel) -> Path:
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
        f"<!DOCTYPE html><html><head><meta charset='utf-8'><title>{spec.identifier}</title></head><body>"
        f"<h1>{spec.identifier} {__version__}</h1><p>{spec.summary}</p><ul>{links}</ul></body></html>\n",
        encoding="utf-8",
    )
    return folder


class _isolated_import_state:
    """pythonfmu's builder imports the slave module and leaves it (and its folder) in sys.modules and
    sys.path; undo that, so that an FMU loaded later by this process imports its own copy."""

    def __init__(self, modules=(SLAVE_MODULE, IMPL_MODULE)):
        self._modules = tuple(modules)

    def __enter__(self):
        self._path = list(sys.path)
        self._had = {m for m in self._modules if m in sys.modules}
        return self

    def __exit__(self, *exc):
        sys.path[:] = self._path
        for m in self._modules:
            if m not in self._had:
                sys.modules.pop(m, None)
        return False


def _finish(raw: Path, out: Path, bundled: bool, spec: FmuModel) -> None:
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
        "slave_module": spec.slave_module,
        "model_identifier": spec.identifier,
        "resources_sha256": content_digest,
        "built_with_python": sys.version.split()[0],
    }
    with zipfile.ZipFile(out, "w", compression=zipfile.ZIP_DEFLATED) as zout:
        variables, initial_dependencies = spec.table()
        zout.writestr("modelDescription.xml", complete(md, content_digest=content_digest, version=__version__,
                                                       variables=variables,
                                                       initial_dependencies=initial_dependencies))
        for zi, data in entries:
            if zi.filename != "modelDescription.xml":
                zout.writestr(zi.filename, data)
        zout.writestr(f"resources/{BUILD_INFO}", json.dumps(info, indent=2) + "\n")
