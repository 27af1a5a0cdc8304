"""FMI 3.0 co-simulation slave of the LDVM aerofoil (pythonfmu3 0.3.4), model identifier ``LdvmAero3``.

The same behaviour as the FMI 2.0 slave (``ldvm_cosim_aero_impl``): every call goes to
:class:`ldvm_cosim.fmu.aero.adapter.AeroAdapter`, no exception leaves a method, the variables are those
of ``interface/VARIABLES.md`` with the FMI 3.0 types (Real → Float64, Integer → Int32). pythonfmu3
imports this module once per process (unlike pythonfmu 0.7.0), so the class is defined here; its
line must read ``class LdvmAero3(Fmi3Slave):`` (pythonfmu3 finds it with a regular expression).
Build with ``ldvm_cosim.fmu.build3.build_fmu3``. Optional: FMI 2.0 is the supported interface.
"""

from functools import partial

from pythonfmu3 import Boolean, Fmi3Causality, Fmi3Initial, Fmi3Slave, Fmi3Variability, Float64, Int32, String
from pythonfmu3.default_experiment import DefaultExperiment
from pythonfmu3.enums import Fmi3Status
from pythonfmu3.logmsg import LogMsg
from pythonfmu3.unit import Unit

import ldvm_cosim
from ldvm_cosim.fmu.aero.adapter import AeroAdapter
from ldvm_cosim.fmu.slave_support import AdapterForwarding, guard, make_emit, neutral, tidy_sys_path
from ldvm_cosim.fmu.aero.variables import UNITS, VARIABLES

try:  # see ldvm_cosim_aero_impl: import now, report a failure at exitInitializationMode
    import ldvm_cosim.aero.solver  # noqa: F401
except BaseException:
    pass
try:
    import ldvm_cosim.recording.writer  # noqa: F401
except BaseException:
    pass

TIME_VR = len(VARIABLES)  # FMI 3.0 needs one independent variable: "time", after the table's variables
_TYPES = {"Real": Float64, "Integer": Int32, "Boolean": Boolean, "String": String}
_STATUS = {0: Fmi3Status.ok, 1: Fmi3Status.warning, 2: Fmi3Status.discard, 3: Fmi3Status.error}
_INITIAL = {"input": None, "output": Fmi3Initial.calculated, "parameter": Fmi3Initial.exact}


def _log_message(status, category, text):
    return LogMsg(status, category, text, False)


class LdvmAero3(AdapterForwarding, Fmi3Slave):
    """The LDVM aerofoil as an FMI 3.0 co-simulation slave (see the module docstring). The methods
    named alike in FMI 2.0 and 3.0 (life cycle, Boolean and String values, FMU state) are
    :class:`~ldvm_cosim.fmu.slave_support.AdapterForwarding`'s, as in the FMI 2.0 slave."""

    variables = VARIABLES

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.author = "ldvm-cosim"
        self.description = ("LDVM unsteady aerofoil (LESP-modulated discrete-vortex method) with a trailing-edge "
                            "flap: body state at the end of each step in, loads out")
        self.license = "MIT"
        self.version = ldvm_cosim.__version__
        self.default_experiment = DefaultExperiment(start_time=0.0, stop_time=10.0, step_size=0.015)
        self._adapter = AeroAdapter(make_emit(self.log_queue, _log_message, _STATUS, printf_escape=False))
        used = {v.unit for v in VARIABLES if v.unit}
        self.register_units([Unit(name, **UNITS[name]) for name in sorted(used)])
        values = self._adapter.values
        for vr, var in enumerate(VARIABLES):
            extra = {"unit": var.unit} if var.type == "Real" and var.unit else {}
            mv = _TYPES[var.type](
                var.name,
                causality=getattr(Fmi3Causality, var.causality),
                variability=getattr(Fmi3Variability, var.variability),
                initial=_INITIAL[var.causality],
                description=var.description,
                getter=partial(values.__getitem__, vr),
                setter=partial(values.__setitem__, vr),
                **extra,
            )
            self.register_variable(mv, nested=False)
        self.register_variable(Float64("time", causality=Fmi3Causality.independent,
                                       variability=Fmi3Variability.continuous, unit="s",
                                       description="Simulation time", getter=partial(getattr, self._adapter, "time")),
                               nested=False)
        tidy_sys_path(self.resources)

    # -- life cycle (the rest is AdapterForwarding's) ----------------------------------------------
    @guard("setupExperiment")
    def setup_experiment(self, start_time, *args):
        self._adapter.setup_experiment(start_time)

    # -- values ------------------------------------------------------------------------------------
    @guard("getFloat64", default=neutral("Real"))
    def get_float64(self, vrs):
        if TIME_VR in vrs:
            return [self._adapter.time if vr == TIME_VR else self._adapter.get("Real", [vr])[0] for vr in vrs]
        return self._adapter.get("Real", vrs)

    @guard("getInt32", default=neutral("Integer"))
    def get_int32(self, vrs):
        return self._adapter.get("Integer", vrs)

    @guard("setFloat64")
    def set_float64(self, vrs, values):
        self._adapter.set("Real", vrs, values)

    @guard("setInt32")
    def set_int32(self, vrs, values):
        self._adapter.set("Integer", vrs, values)
