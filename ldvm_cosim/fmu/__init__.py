"""The LDVM aerofoil (``LdvmAero.fmu``) and the typical section (``LdvmSection.fmu``) as FMI 2.0
co-simulation FMUs, built with pythonfmu 0.7.0.

* :mod:`.variables` — the variable table (names, types, units, value references);
* :mod:`.adapter` — the FMU's behaviour in plain Python (the slave in ``interface/`` delegates to it);
* :mod:`.parameters` — FMU parameters to :class:`~ldvm_cosim.SolverConfig`;
* :mod:`.fmustate` — the FMU state and its byte form;
* :mod:`.model_description` — completion of pythonfmu's modelDescription.xml;
* :mod:`.build` — :func:`build_fmu`; :mod:`.validate` — :func:`validate_fmu`;
* :mod:`.drive` — helpers to run the FMU with fmpy (input tables, a logging slave);
* the section FMU: :mod:`.section_variables` (its table), :mod:`.section_parameters` (parameters
  to a ``TypicalSection``), :mod:`.section_adapter` (its behaviour).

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
