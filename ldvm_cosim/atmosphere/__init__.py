"""The atmosphere as an input of the aerofoil: gust profiles, functions of time for ``simulate``.

* :mod:`.profiles` — sharp-edged, 1 − cos, harmonic and tabulated vertical gusts, and
  :func:`~.profiles.gust_from_dict` for a case file's ``[gust]`` section;
* :mod:`.response` — the coupled typical section in a gust (explicit or implicit master, Python or
  the two FMUs);
* :mod:`.envelope` — the peak loads against the 1 − cos gradient length H, LDVM and the linear
  reference of :mod:`ldvm_cosim.theory.gust_section`.

A profile is a callable ``gust(t) -> w``: the vertical gust velocity (positive up, in the units of
``u_ref``) reaching the aerofoil's leading edge at time t; :func:`ldvm_cosim.simulate.simulate`
passes ``gust(t)`` at the end of every step to ``AeroSolver.step`` (its contract, item 7, and
``docs/formulation.md`` §14).
"""

from .profiles import GUST_KINDS, Gust, Harmonic, OneMinusCosine, SharpEdged, Tabulated, gust_from_dict

__all__ = ["GUST_KINDS", "Gust", "Harmonic", "OneMinusCosine", "SharpEdged", "Tabulated", "gust_from_dict"]
