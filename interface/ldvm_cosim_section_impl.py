"""FMI 2.0 co-simulation slave of the typical section (pythonfmu 0.7.0), model identifier ``LdvmSection``.

A thin shell, like the aerofoil's ``ldvm_cosim_aero_impl``: every call is forwarded to
:class:`ldvm_cosim.fmu.section_adapter.SectionAdapter`, which owns the values, the
:class:`~ldvm_cosim.structure.TypicalSection` and the FMU state; no exception ever leaves a method
called by the host (pythonfmu 0.7.0 turns one into fmi2Fatal and drops the instance). Failures are
logged (with logging on), shown in the ``last_error`` output, and a failed step returns fmi2Discard.

The loads go in (``lift``, ``moment``, ``hinge_moment``: the aerofoil FMU's outputs), the motion
comes out (``alpha`` … ``beta_dot``: the aerofoil FMU's inputs), so an SSP system connects the two
name to name. Build with ``ldvm-cosim fmu build --model section``; the variables are documented in
``interface/VARIABLES.md``.
"""

from functools import partial

from pythonfmu import Boolean, Fmi2Causality, Fmi2Initial, Fmi2Slave, Fmi2Variability, Integer, Real, String
from pythonfmu.default_experiment import DefaultExperiment
from pythonfmu.enums import Fmi2Status
from pythonfmu.logmsg import LogMsg

import ldvm_cosim  # pure Python down to the adapter
from ldvm_cosim.fmu import fmustate
from ldvm_cosim.fmu.section_adapter import STATE_MAGIC, SectionAdapter
from ldvm_cosim.fmu.section_variables import VARIABLES
from ldvm_cosim.fmu.slave_support import discard, guard, make_emit, neutral, tidy_sys_path

# Import the section (numpy) now, while the FMU's resources folder surely exists; a failure is
# reported by exitInitializationMode and every doStep instead (never at instantiation).
try:
    import ldvm_cosim.structure.section  # noqa: F401
except BaseException:
    pass

_NAMESPACES = []


def hold_namespace(namespace):
    """Take one reference to the entry module's namespace per execution (see ldvm_cosim_section_slave)."""
    _NAMESPACES.append(namespace)


_TYPES = {"Real": Real, "Integer": Integer, "Boolean": Boolean, "String": String}
_STATUS = {0: Fmi2Status.ok, 1: Fmi2Status.warning, 2: Fmi2Status.discard, 3: Fmi2Status.error}
_INITIAL = {"input": None, "output": Fmi2Initial.calculated, "parameter": Fmi2Initial.exact}


class LdvmSection(Fmi2Slave):
    """The typical section (plunge, pitch, flap; Newmark) as an FMI 2.0 co-simulation slave."""

    author = "ldvm-cosim"
    description = ("Typical section (plunge, pitch, optional flap; linear, cubic or freeplay springs; Newmark "
                   "average acceleration): aerodynamic loads in, motion out")
    license = "MIT"
    version = ldvm_cosim.__version__
    default_experiment = DefaultExperiment(start_time=0.0, stop_time=10.0, step_size=0.05)

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self._adapter = SectionAdapter(make_emit(self.log_queue, LogMsg, _STATUS))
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
        # Nothing may be logged here (pythonfmu 0.7.0 crashes in fmi2FreeInstance on a message
        # queued during instantiation). See interface/README.md.

    # -- life cycle --------------------------------------------------------------------------------
    @guard("setupExperiment")
    def setup_experiment(self, start_time, stop_time=None, tolerance=None):
        self._adapter.setup_experiment(start_time)
        where = getattr(ldvm_cosim, "__file__", "?")
        self._adapter._info(f"LdvmSection: instance {self.instance_name!r}, ldvm_cosim "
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
        try:
            self._adapter._emit = discard
            self._adapter.close()
        except BaseException:
            pass

    # -- values ------------------------------------------------------------------------------------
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
            return fmustate.to_bytes(state, ldvm_cosim.__version__, variables=VARIABLES, magic=STATE_MAGIC)
        except BaseException:
            return b""

    @staticmethod
    def _fmu_state_from_bytes(data):
        try:
            return fmustate.from_bytes(data, variables=VARIABLES, magic=STATE_MAGIC)
        except BaseException as exc:
            return fmustate.InvalidState(f"deSerializeFMUstate: {exc}")
