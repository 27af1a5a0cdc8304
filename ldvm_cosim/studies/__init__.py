"""The propulsion studies: the Anderson et al. (1998) recreation and the flap study.

* :mod:`.cycles` — automatic choice of the averaged cycles, periodicity check.
* :mod:`.reference` — the digitised data of Anderson et al. and the four cases.
* :mod:`.linear` — linear theory of the Anderson kinematics; the sign of the pitch power.
* :mod:`.anderson`, :mod:`.flap` — figures and tables from sweep results.
* :mod:`.wake` — wake pictures from recordings; :mod:`.report` — the Markdown reports.

The runs themselves are sweeps (``examples/sweeps/*.toml``, :mod:`ldvm_cosim.sweep`).
"""

from .cycles import PeriodicAnalysis, periodic_analysis
from .linear import LinearPropulsion, anderson_linear, energy_check, heave_pitch_linear
from .reference import CASES, AndersonCase, ReferenceData, load_reference

__all__ = ["PeriodicAnalysis", "periodic_analysis", "LinearPropulsion", "anderson_linear", "heave_pitch_linear",
           "energy_check", "CASES", "AndersonCase", "ReferenceData", "load_reference"]
