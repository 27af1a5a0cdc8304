"""The five short runs of tests/data/step_reference.npz (see make_step_reference.py): public API only,
so that the numpy formulation's code can run them too."""

import hashlib
import math

import numpy as np

from ldvm_cosim import BodyState, SolverConfig, WakeManagement


def numerics_fingerprint() -> str:
    """12 hex digits that change when this machine's numpy or BLAS rounds differently: the bits of
    the numpy functions and the matrix product the step uses, on fixed arguments. numpy's
    vectorised transcendental functions and the BLAS kernels are chosen by the CPU (AVX2, AVX-512),
    and the same code gives other last bits on another kind of CPU: a bitwise reference holds on
    the kind of machine that made it."""
    rng = np.random.default_rng(12345)
    x = rng.uniform(-1.5, 1.5, 4099)
    y = rng.uniform(-1.0, 1.0, 4099)
    m = rng.standard_normal((71, 70))
    v = rng.standard_normal(70)
    h = hashlib.sha256()
    for a in (np.tan(x), np.sin(x), np.cos(x), np.arccos(y), np.arctan2(y, x), np.hypot(x, y),
              np.power(np.abs(x), 4.0), np.sqrt(np.abs(x)), np.exp(y), m @ v, np.sum(x)):
        h.update(np.ascontiguousarray(a).tobytes())
    return h.hexdigest()[:12]


def motion(t):
    """Heave 0.25c, pitch 10° 90° ahead, flap 10° in phase with the heave, ω = 2 U/c."""
    w, a0, b0 = 2.0, math.radians(10.0), math.radians(10.0)
    return BodyState(alpha=a0 * math.cos(w * t), alpha_dot=-a0 * w * math.sin(w * t), h=0.25 * math.sin(w * t),
                     h_dot=0.5 * math.cos(w * t), beta=b0 * math.sin(w * t), beta_dot=b0 * w * math.cos(w * t))


CASES = {
    "flat_lev_managed": (SolverConfig(pivot=1 / 3, lesp_crit=0.11, dt=0.015,
                                      wake=WakeManagement(remove_beyond=2.0, merge_beyond=1.0, merge_tolerance=1e-3)),
                         300, 0.015),
    "flat_lev_removal": (SolverConfig(pivot=1 / 3, lesp_crit=0.11, dt=0.015, wake=WakeManagement(remove_beyond=1.0)),
                         300, 0.015),
    "flat_closed_form_lev": (SolverConfig(pivot=0.25, lesp_crit=0.15, dt=0.015, scheme="classic"), 200, 0.015),
    "naca_flap_substeps": (SolverConfig(foil="NACA2412", pivot=0.25, hinge=0.7, lesp_crit=0.15, dt=0.01), 100, 0.03),
    "fast_summation": (SolverConfig(pivot=1 / 3, lesp_crit=0.11, dt=0.015, fast_summation=60), 150, 0.015),
}
FIELDS = ("cl", "cd", "cm", "ch", "cn", "cs", "lesp", "gamma_bound", "gamma_tev", "gamma_lev")
