"""Flutter of the typical section: linear theory (Theodorsen exact, Jones state space) and the
coupled LDVM + section simulation in the time domain (growth rates, flutter speed, limit cycles).

The time-domain part (:mod:`.time_domain`) and the ``ldvm-cosim flutter`` workflow (:mod:`.study`,
:mod:`.cases`, :mod:`.workflow`, :mod:`.report`, :mod:`.plots`, :mod:`.recorded`) are imported on
first use, so that importing the linear solvers does not load the aerofoil solver.
"""

from .linear import (
    FlutterResult,
    RootLocus,
    VgCurves,
    divergence_speed,
    flutter_exact,
    flutter_jones,
    jones_root_locus,
    jones_state_matrix,
    vg_curves,
)

_TIME_DOMAIN = {
    "coupled_run", "find_flutter_speed", "growth_rate", "limit_cycle", "log_decrement", "modal_fit",
    "suggested_time_step", "aero_config_for", "linear_reference", "GrowthRate", "LimitCycle", "ModalFit",
    "SpeedEvaluation", "TimeDomainFlutter",
}
_WORKFLOW = {"FlutterStudy": "study", "load_study": "cases", "run_study": "workflow", "run_limit_cycle": "workflow"}

__all__ = [
    "FlutterResult",
    "RootLocus",
    "VgCurves",
    "divergence_speed",
    "flutter_exact",
    "flutter_jones",
    "jones_root_locus",
    "jones_state_matrix",
    "vg_curves",
    *sorted(_TIME_DOMAIN),
    *sorted(_WORKFLOW),
]


def __getattr__(name):
    """The time-domain and workflow names, imported on first use (module ``__getattr__``).

    Parameters
    ----------
    name : str
        The attribute asked for.

    Returns
    -------
    object
        The attribute of :mod:`.time_domain`, or of the workflow module (:mod:`.study`, :mod:`.cases`,
        :mod:`.workflow`) that defines it.

    Raises
    ------
    AttributeError
        If ``name`` is none of them.
    """
    if name in _TIME_DOMAIN:
        from . import time_domain

        return getattr(time_domain, name)
    if name in _WORKFLOW:
        import importlib

        return getattr(importlib.import_module(f".{_WORKFLOW[name]}", __name__), name)
    raise AttributeError(name)
