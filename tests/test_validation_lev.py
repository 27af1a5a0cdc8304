"""LEV-shedding cases converge with the time step (validation suite: pytest -m validation)."""

import math

import numpy as np
import pytest

from ldvm_cosim import SolverConfig
from ldvm_cosim.analysis import cycle_analysis
from ldvm_cosim.motion import anderson
from ldvm_cosim.simulate import simulate

DTS = (0.015, 0.0125, 0.01, 0.0075)


@pytest.mark.validation
@pytest.mark.parametrize("lesp_crit", [0.11, 0.19])
def test_lev_case_converges_with_dt(lesp_crit):
    kin = anderson(0.75, math.radians(38.1), math.radians(75), 0.355, reading="pitch_amplitude", strouhal_basis="heave")
    assert kin.theta0 == pytest.approx(math.radians(38.1))
    motion = kin.motion()
    period = 2 * math.pi / kin.omega
    ct, cp = [], []
    for dt in DTS:
        h = simulate(SolverConfig(pivot=1 / 3, lesp_crit=lesp_crit, dt=dt), motion, duration=6 * period)
        assert np.max(np.abs(h["cl"][1:])) <= 10.0, dt
        assert np.sum(h["lev_shed"]) > 0
        res = cycle_analysis(h, period, cycles=(3, 6))
        assert res.cp > 0 and 0 < res.eta < 1, (dt, res)
        ct.append(res.ct)
        cp.append(res.cp)
    for values in (ct, cp):
        mean = np.mean(values)
        assert np.all(np.abs(np.array(values) / mean - 1) <= 0.05), values
