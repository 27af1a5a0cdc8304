"""FMI 2.0 co-simulation slave of the LDVM aerofoil (pythonfmu 0.7.0), model identifier ``LdvmAero``.

A thin shell: every call is forwarded to :class:`ldvm_cosim.fmu.aero.adapter.AeroAdapter`, which owns the
values, the solver and the FMU state; the FMI plumbing, and the guarantee that no exception ever
leaves a method called by the host, are :class:`ldvm_cosim.fmu.fmi2_shell.AdapterSlave`'s (shared
with the section's slave).

pythonfmu 0.7.0 re-executes the FMU's entry module (``ldvm_cosim_aero_slave``) for every instance,
so the class lives here, in a module imported once. Both names are unique to the project:
pythonfmu imports into the host's one Python interpreter, where two FMUs whose modules share a name
would collide (the first one loaded wins). Build with ``ldvm-cosim fmu build``; the variables are
documented in ``interface/VARIABLES.md``.
"""

from pythonfmu.default_experiment import DefaultExperiment

from ldvm_cosim.fmu.aero.adapter import AeroAdapter
from ldvm_cosim.fmu.fmi2_shell import AdapterSlave, hold_namespace  # noqa: F401 (for ldvm_cosim_aero_slave)
from ldvm_cosim.fmu.aero.variables import VARIABLES

# Import the solver (numpy, scipy, numba) and the recorder (mcap, protobuf) now, while the FMU's
# resources folder surely exists. If that fails, instantiation still succeeds and the failure is
# reported where the FMI can report it: exitInitializationMode logs it and every doStep fails
# with it (an exception here would leave pythonfmu 0.7.0 with an unusable instance).
try:
    import ldvm_cosim.aero.solver  # noqa: F401
except BaseException:
    pass
try:
    import ldvm_cosim.recording.writer  # noqa: F401
except BaseException:
    pass


class LdvmAero(AdapterSlave):
    """The LDVM aerofoil as an FMI 2.0 co-simulation slave (see the module docstring)."""

    description = ("LDVM unsteady aerofoil (LESP-modulated discrete-vortex method) with a trailing-edge flap: "
                   "body state at the end of each step in, loads out")
    default_experiment = DefaultExperiment(start_time=0.0, stop_time=10.0, step_size=0.015)
    adapter_class = AeroAdapter
    variables = VARIABLES
