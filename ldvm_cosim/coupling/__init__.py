"""Coupling masters: the aerofoil and the structure, each behind its own step call.

::

    from ldvm_cosim.coupling import ExplicitStaggered, ImplicitIterative
    master = ImplicitIterative(aero, structure, initial=BodyState(alpha=0.01))
    hist = master.run(n_steps=2000, dt=0.015)      # CouplingHistory: numpy arrays per step
    hist.t, hist.alpha, hist.h, hist.cl, hist.iterations

The components are duck-typed (:mod:`.components`): the aerofoil is anything with
``step(BodyState, dt) -> loads`` (an ``AeroSolver``, a ``Recorder`` around one, an FMU adapter) and,
for the implicit master, ``get_state()`` / ``set_state(state)``; the structure is anything with the
step interface of :class:`~ldvm_cosim.structure.TypicalSection`. The same masters drive the FMUs
(``LdvmAero.fmu``, ``LdvmSection.fmu``) through fmpy with the components of
:mod:`ldvm_cosim.coupling.fmu_components` (``AeroFmu``, ``SectionFmu``; imported on demand).
"""

from .components import AeroComponent, CouplingDiverged, StructureComponent
from .explicit import ExplicitStaggered
from .history import CouplingHistory
from .implicit import ImplicitIterative
from .predictors import LoadPredictor
from .relaxation import AitkenRelaxation, ConstantRelaxation

__all__ = [
    "AeroComponent",
    "AitkenRelaxation",
    "ConstantRelaxation",
    "CouplingDiverged",
    "CouplingHistory",
    "ExplicitStaggered",
    "ImplicitIterative",
    "LoadPredictor",
    "StructureComponent",
]
