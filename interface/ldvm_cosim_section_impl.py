"""FMI 2.0 co-simulation slave of the typical section (pythonfmu 0.7.0), model identifier ``LdvmSection``.

A thin shell, like the aerofoil's ``ldvm_cosim_aero_impl``: every call is forwarded to
:class:`ldvm_cosim.fmu.section.adapter.SectionAdapter`, which owns the values, the
:class:`~ldvm_cosim.structure.TypicalSection` and the FMU state; the FMI plumbing (no exception
ever leaves a method called by the host) is :class:`ldvm_cosim.fmu.fmi2_shell.AdapterSlave`'s.

The loads go in (``lift``, ``moment``, ``hinge_moment``: the aerofoil FMU's outputs), the motion
comes out (``alpha`` … ``beta_dot``: the aerofoil FMU's inputs; ``h_ddot``, ``alpha_ddot``,
``beta_ddot``: the plate FMU's rigid-acceleration inputs), so an SSP system connects them name to
name. Build with ``ldvm-cosim fmu build --model section``; the variables are documented in
``interface/VARIABLES.md``.
"""

from pythonfmu.default_experiment import DefaultExperiment

from ldvm_cosim.fmu.fmi2_shell import AdapterSlave, hold_namespace  # noqa: F401 (for ldvm_cosim_section_slave)
from ldvm_cosim.fmu.section.adapter import STATE_MAGIC, SectionAdapter
from ldvm_cosim.fmu.section.variables import VARIABLES

# Import the section (numpy) now, while the FMU's resources folder surely exists; a failure is
# reported by exitInitializationMode and every doStep instead (never at instantiation).
try:
    import ldvm_cosim.structure.section  # noqa: F401
except BaseException:
    pass


class LdvmSection(AdapterSlave):
    """The typical section (plunge, pitch, flap; Newmark) as an FMI 2.0 co-simulation slave."""

    description = ("Typical section (plunge, pitch, optional flap; linear, cubic or freeplay springs; Newmark "
                   "average acceleration): aerodynamic loads in, motion and accelerations out")
    default_experiment = DefaultExperiment(start_time=0.0, stop_time=10.0, step_size=0.05)
    adapter_class = SectionAdapter
    variables = VARIABLES
    state_magic = STATE_MAGIC
