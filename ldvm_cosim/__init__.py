"""ldvm-cosim: the LDVM unsteady aerofoil model with a trailing-edge flap, as a co-simulation component.

The minimal public API (stable; add to it freely, rename none of it)::

    from ldvm_cosim import AeroSolver, SolverConfig, BodyState
    solver = AeroSolver(SolverConfig(foil="flat", pivot=0.25, hinge=0.75, lesp_crit=None, dt=0.015))
    loads = solver.step(BodyState(alpha=0.01), dt=0.015)   # body state at the END of the step
"""

from .aero.config import CLASSIC, CONVERGED, Scheme, SolverConfig, WakeManagement
from .aero.state import BodyState, Loads

__version__ = "0.2.0"

__all__ = [
    "AeroSolver",
    "BodyState",
    "Loads",
    "Scheme",
    "SolverConfig",
    "WakeManagement",
    "CLASSIC",
    "CONVERGED",
    "simulate",
    "__version__",
]


def __getattr__(name):  # lazy: importing the package does not compile the numba kernels
    if name == "AeroSolver":
        from .aero.solver import AeroSolver

        return AeroSolver
    if name == "simulate":
        from .simulate import simulate

        return simulate
    raise AttributeError(name)
