"""Entry module of the LdvmSection FMU (typical section) for pythonfmu 0.7.0 (named in resources/slavemodule.txt).

The same arrangement as the aerofoil's ``ldvm_cosim_aero_slave``: pythonfmu 0.7.0 executes this
file again for every fmi2Instantiate and keeps every class it finds here alive, and it releases one
reference to this module's namespace that it never took. So this file holds nothing but an import
of the class (which lives in ``ldvm_cosim_section_impl``, imported once per process) and a call
that takes one reference to the namespace per execution. Both module names are unique to the
project and differ from the aerofoil FMU's: all FMUs of a process share one Python interpreter and
one ``sys.modules``. See interface/README.md.
"""
from ldvm_cosim_section_impl import LdvmSection, hold_namespace  # noqa: F401

hold_namespace(globals())
