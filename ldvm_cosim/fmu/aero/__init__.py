"""The aerofoil FMU (``LdvmAero``): its variable table, its parameters and the adapter that drives
:class:`~ldvm_cosim.aero.solver.AeroSolver` behind the FMI calls."""
