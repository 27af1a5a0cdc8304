"""Flutter of the typical section: linear theory (Theodorsen exact, Jones state space) and the
coupled LDVM + section simulation in the time domain (growth rates, flutter speed, limit cycles).

The time-domain part (:mod:`.time_domain`, :mod:`.workflow`) is imported on first use, so that
importing the linear solvers does not load the aerofoil solver.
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
_WORKFLOW = {"FlutterStudy", "run_study", "load_study", "run_limit_cycle"}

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
    if name in _TIME_DOMAIN:
        from . import time_domain

        return getattr(time_domain, name)
    if name in _WORKFLOW:
        from . import workflow

        return getattr(workflow, name)
    raise AttributeError(name)
