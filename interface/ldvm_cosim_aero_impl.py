"""FMI 2.0 co-simulation slave of the LDVM aerofoil (pythonfmu 0.7.0), model identifier ``LdvmAero``.

A thin shell: every call is forwarded to :class:`ldvm_cosim.fmu.adapter.AeroAdapter`, which owns the
values, the solver and the FMU state. What this shell adds is the FMI plumbing and one guarantee:
no exception ever leaves a method called by the host. (pythonfmu 0.7.0 turns an escaping
exception into fmi2Fatal and drops its reference to the Python object; a host that goes on calling
the instance then crashes.) Failures are logged through the FMU logger (with logging on), shown in
the ``last_error`` output, and reported as a failed step (``doStep`` returns fmi2Discard).

pythonfmu 0.7.0 re-executes the FMU's entry module (``ldvm_cosim_aero_slave``) for every instance,
so the class lives here, in a module imported once. Both names are unique to the project:
pythonfmu imports into the host's one Python interpreter, where two FMUs whose modules share a name
would collide (the first one loaded wins). Build with ``ldvm-cosim fmu build``; the variables are
documented in ``interface/VARIABLES.md``.
"""

from functools import partial

from pythonfmu import Boolean, Fmi2Causality, Fmi2Initial, Fmi2Slave, Fmi2Variability, Integer, Real, String
from pythonfmu.default_experiment import DefaultExperiment
from pythonfmu.enums import Fmi2Status
from pythonfmu.logmsg import LogMsg

import ldvm_cosim  # pure Python down to the adapter: importing it needs no numpy
from ldvm_cosim.fmu import fmustate
from ldvm_cosim.fmu.adapter import AeroAdapter
from ldvm_cosim.fmu.slave_support import discard, guard, make_emit, neutral, tidy_sys_path
from ldvm_cosim.fmu.variables import VARIABLES

# Import the solver (numpy, scipy, numba) and the recorder (mcap, protobuf) now, while the FMU's
# resources folder surely exists. If that fails, instantiation still succeeds and the failure is
# reported where the FMI can report it: exitInitializationMode logs it and every doStep fails
# with it (an exception here would leave pythonfmu 0.7.0 with an unusable instance).
try:
    import ldvm_cosim.solver  # noqa: F401
except BaseException:
    pass
try:
    import ldvm_cosim.recording.writer  # noqa: F401
except BaseException:
    pass

_NAMESPACES = []


def hold_namespace(namespace):
    """Take one reference to the entry module's namespace per execution (see ldvm_cosim_aero_slave)."""
    _NAMESPACES.append(namespace)


_TYPES = {"Real": Real, "Integer": Integer, "Boolean": Boolean, "String": String}
_STATUS = {0: Fmi2Status.ok, 1: Fmi2Status.warning, 2: Fmi2Status.discard, 3: Fmi2Status.error}
_INITIAL = {"input": None, "output": Fmi2Initial.calculated, "parameter": Fmi2Initial.exact}


class LdvmAero(Fmi2Slave):
    """The LDVM aerofoil as an FMI 2.0 co-simulation slave (see the module docstring)."""

    author = "ldvm-cosim"
    description = ("LDVM unsteady aerofoil (LESP-modulated discrete-vortex method) with a trailing-edge flap: "
                   "body state at the end of each step in, loads out")
    license = "MIT"
    version = ldvm_cosim.__version__
    default_experiment = DefaultExperiment(start_time=0.0, stop_time=10.0, step_size=0.015)

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self._adapter = AeroAdapter(make_emit(self.log_queue, LogMsg, _STATUS))
        values = self._adapter.values
        for vr, var in enumerate(VARIABLES):
            sv = _TYPES[var.type](
                var.name,
                causality=getattr(Fmi2Causality, var.causality),
                variability=getattr(Fmi2Variability, var.variability),
                initial=_INITIAL[var.causality],
                description=var.description,
                getter=partial(values.__getitem__, vr),
                setter=partial(values.__setitem__, vr),
            )
            self.register_variable(sv, nested=False)
        tidy_sys_path(self.resources)
        # Nothing may be logged here: pythonfmu 0.7.0 crashes (use after free) in fmi2FreeInstance
        # when a message queued during instantiation is still pending. See interface/README.md.

    # -- life cycle --------------------------------------------------------------------------------
    @guard("setupExperiment")
    def setup_experiment(self, start_time, stop_time=None, tolerance=None):
        self._adapter.setup_experiment(start_time)
        where = getattr(ldvm_cosim, "__file__", "?")
        self._adapter._info(f"LdvmAero: instance {self.instance_name!r}, ldvm_cosim "
                            f"{ldvm_cosim.__version__} from {where}")

    @guard("enterInitializationMode")
    def enter_initialization_mode(self):
        self._adapter.enter_initialisation()

    @guard("exitInitializationMode")
    def exit_initialization_mode(self):
        self._adapter.exit_initialisation()

    @guard("doStep", default=False)
    def do_step(self, current_time, step_size):
        return self._adapter.do_step(current_time, step_size)

    @guard("terminate")
    def terminate(self):
        self._adapter.terminate()

    def __del__(self):
        # close the recording of an instance freed without fmi2Terminate, logging nothing (the
        # queue is not flushed any more at this point, see __init__)
        try:
            self._adapter._emit = discard
            self._adapter.close()
        except BaseException:
            pass

    # -- values (fast paths: one list indexed by value reference) ----------------------------------
    @guard("getReal", default=neutral("Real"))
    def get_real(self, vrs):
        return self._adapter.get("Real", vrs)

    @guard("getInteger", default=neutral("Integer"))
    def get_integer(self, vrs):
        return self._adapter.get("Integer", vrs)

    @guard("getBoolean", default=neutral("Boolean"))
    def get_boolean(self, vrs):
        return self._adapter.get("Boolean", vrs)

    @guard("getString", default=neutral("String"))
    def get_string(self, vrs):
        return self._adapter.get("String", vrs)

    @guard("setReal")
    def set_real(self, vrs, values):
        self._adapter.set("Real", vrs, values)

    @guard("setInteger")
    def set_integer(self, vrs, values):
        self._adapter.set("Integer", vrs, values)

    @guard("setBoolean")
    def set_boolean(self, vrs, values):
        self._adapter.set("Boolean", vrs, values)

    @guard("setString")
    def set_string(self, vrs, values):
        self._adapter.set("String", vrs, values)

    # -- FMU state ---------------------------------------------------------------------------------
    @guard("getFMUstate", default=lambda: fmustate.InvalidState("getFMUstate failed"))
    def _get_fmu_state(self):
        return self._adapter.get_state()

    @guard("setFMUstate")
    def _set_fmu_state(self, state):
        self._adapter.set_state(state)

    @staticmethod
    def _fmu_state_to_bytes(state):
        try:
            if isinstance(state, fmustate.InvalidState):
                return b""
            return fmustate.to_bytes(state, ldvm_cosim.__version__)
        except BaseException:
            return b""

    @staticmethod
    def _fmu_state_from_bytes(data):
        try:
            return fmustate.from_bytes(data)
        except BaseException as exc:
            return fmustate.InvalidState(f"deSerializeFMUstate: {exc}")

