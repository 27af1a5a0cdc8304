"""The LDVM aerofoil (``LdvmAero.fmu``), the typical section (``LdvmSection.fmu``) and the flexible
plate (``LdvmPlate.fmu``) as FMI 2.0 co-simulation FMUs, built with pythonfmu 0.7.0.

Four rooms:

* :mod:`.aero` — the aerofoil FMU: :mod:`.aero.variables` (the variable table: names, types,
  units, value references), :mod:`.aero.parameters` (FMU parameters to a
  :class:`~ldvm_cosim.SolverConfig`), :mod:`.aero.adapter` (the FMU's behaviour in plain Python;
  the slave in ``interface/`` delegates to it);
* :mod:`.section` — the typical-section FMU, the same three: :mod:`.section.variables`,
  :mod:`.section.parameters`, :mod:`.section.adapter`;
* :mod:`.plate` — the flexible-plate FMU, the same three: :mod:`.plate.variables`,
  :mod:`.plate.parameters`, :mod:`.plate.adapter`;
* the plumbing they share: :mod:`.structure_adapter` (the section's and the plate's life cycle),
  :mod:`.parameter_values` (their parameter readers), :mod:`.adapter_base` (the FMI life cycle), :mod:`.slave_support` and
  :mod:`.fmi2_shell` (the pythonfmu slaves), :mod:`.fmustate` (the FMU state and its checked byte
  form), :mod:`.model_description` (completing pythonfmu's modelDescription.xml), :mod:`.build`
  and :mod:`.build3` (:func:`build_fmu`; ``status_gate.c``, the FMI status gate), :mod:`.validate`
  (:func:`validate_fmu`), :mod:`.docs`, :mod:`.ssp` (the SSP systems), :mod:`.drive` and
  :mod:`.testing` (running an FMU with fmpy).

Nothing here imports pythonfmu or fmpy until it is used (the slave imports this package inside the
FMU, where only pythonfmu's runtime part is present).
"""

__all__ = ["build_fmu", "validate_fmu", "DEFAULT_FMU_PATH", "MODEL_IDENTIFIER", "SLAVE_MODULE"]


def __getattr__(name):
    if name in ("build_fmu", "DEFAULT_FMU_PATH", "MODEL_IDENTIFIER", "SLAVE_MODULE"):
        from . import build

        return getattr(build, name)
    if name == "validate_fmu":
        from .validate import validate_fmu

        return validate_fmu
    raise AttributeError(name)
