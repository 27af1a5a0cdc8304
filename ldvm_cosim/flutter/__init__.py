"""Linear flutter of the typical section: Theodorsen (exact, k-method) and Jones (state space)."""

from .linear import (
    FlutterResult,
    RootLocus,
    VgCurves,
    flutter_exact,
    flutter_jones,
    jones_root_locus,
    jones_state_matrix,
    vg_curves,
)

__all__ = [
    "FlutterResult",
    "RootLocus",
    "VgCurves",
    "flutter_exact",
    "flutter_jones",
    "jones_root_locus",
    "jones_state_matrix",
    "vg_curves",
]
