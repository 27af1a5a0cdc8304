"""``Scheme(plate_core_swept_tev=True)``: a TEV swept back over the plate is seen through the full core.

By default a TEV's core on the plate is 0.2 times its distance from the trailing edge, so a young TEV
that the reversed flow at the TE carries back over the last nodes acts on them as a near-point
vortex. With the knob its core is at least r_max · min(1, s / r_max), s its distance upstream of the
TE's line: continuous at that line, the LEVs' full core from one core radius upstream on
(docs/formulation.md §12 measures what it does to LEV runs at small time steps).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from ldvm_cosim import AeroSolver, BodyState, SolverConfig
from ldvm_cosim.aero import substep as S
from ldvm_cosim.aero.config import Scheme


def _params(swept: bool, **scheme):
    solver = AeroSolver(SolverConfig(pivot=1 / 3, scheme=Scheme(plate_core_swept_tev=swept, **scheme)))
    return S.Params(*solver._params)


def _cores(swept: bool, s_upstream, alpha=math.radians(20.0), **scheme):
    """Plate cores r_c of TEVs at s_upstream from the TE's line (negative: behind it), 0.001c off the chord."""
    p = _params(swept, **scheme)
    ca, sa = math.cos(alpha), math.sin(alpha)
    x_le, z_le, x_te, z_te = 0.0, 0.0, ca, -sa  # a unit chord at incidence alpha
    s = np.asarray(s_upstream, dtype=float)
    x = x_te - s * ca + 0.001 * sa
    z = z_te + s * sa + 0.001 * ca
    kind = np.zeros(s.size, dtype=np.int8)
    return S._plate_core4(p, x, z, kind, x_te, z_te, S.POW4, x_le, z_le) ** 0.25


def test_the_swept_back_tev_gets_the_ramped_core_and_the_tevs_behind_the_te_are_unchanged():
    s = np.array([-0.05, -0.002, 0.0, 0.002, 0.005, 0.02, 0.05])
    default, swept = _cores(False, s), _cores(True, s)
    d = np.hypot(s, 0.001)
    assert default == pytest.approx(np.minimum(0.2 * d, 0.02), rel=1e-12)
    assert swept[:3] == pytest.approx(default[:3], rel=1e-15)       # behind or on the TE's line
    assert swept[3:] == pytest.approx(np.maximum(default[3:], 0.02 * np.minimum(1.0, s[3:] / 0.02)), rel=1e-12)
    assert swept[4] > 2 * default[4] and swept[5:] == pytest.approx(0.02)


def test_the_core_grows_continuously_from_the_te_line():
    s = np.linspace(-1e-4, 1e-4, 201)
    r = _cores(True, s)
    assert np.max(np.abs(np.diff(r))) < 1e-5


def test_a_zero_largest_core_leaves_the_swept_back_tevs_on_their_distance_core():
    """plate_core_tev_max = 0 is a valid scheme (every TEV core from the ratio, floored at plate_core_tev);
    the knob then has no core to ramp to and changes nothing, rather than dividing by zero."""
    s = np.array([-0.002, 0.002, 0.02])
    swept = _cores(True, s, plate_core_tev_max=0.0)
    assert swept == pytest.approx(_cores(False, s, plate_core_tev_max=0.0), rel=1e-15)


def test_the_knob_must_be_a_bool():
    with pytest.raises(ValueError, match="plate_core_swept_tev"):
        Scheme(plate_core_swept_tev="yes").validate()


def test_off_by_default_and_without_lev_shedding_the_loads_are_the_same():
    """A small-amplitude pitch: no TEV ever passes the TE's line, so the knob changes nothing."""
    out = []
    for swept in (False, True):
        solver = AeroSolver(SolverConfig(pivot=0.25, scheme=Scheme(plate_core_swept_tev=swept)))
        solver.reset(BodyState(alpha=0.0, alpha_dot=0.05))
        out.append([solver.step(BodyState(alpha=0.05 * math.sin(0.015 * (k + 1)),
                                          alpha_dot=0.05 * math.cos(0.015 * (k + 1))), 0.015).cl for k in range(200)])
    assert Scheme().plate_core_swept_tev is False
    assert out[0] == out[1]
