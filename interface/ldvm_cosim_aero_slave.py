"""Entry module of the LdvmAero FMU for pythonfmu 0.7.0 (named in resources/slavemodule.txt).

pythonfmu 0.7.0 executes this file again for every fmi2Instantiate (to find the slave class) and
keeps, per execution, every class it finds here alive, and it also releases one reference to this
module's namespace that it never took. Hence this file holds nothing but an import of the class
(which lives in ``ldvm_cosim_aero_impl``, imported once per process) and a call that takes one
reference to the namespace per execution, to balance pythonfmu's extra release (without it the
namespace is freed after a few instances, and instantiation fails). See interface/README.md.
Both module names are unique to the project: all FMUs share the host's one Python interpreter.
"""
from ldvm_cosim_aero_impl import LdvmAero, hold_namespace  # noqa: F401

hold_namespace(globals())
