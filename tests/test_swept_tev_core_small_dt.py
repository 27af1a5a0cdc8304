"""LEV runs at a small time step with ``Scheme(plate_core_swept_tev=True)``: fewer and smaller
spikes (validation suite).

At Δt = 0.00175 the default scheme lets single runs of the reference kinematics spike: in two of
the four replicas 0–3 (pitch amplitudes 1e-9 rad apart) the largest |Δ²Cl| reaches 57–85 and Cl
puts 8–17 % of its variance above 10× the motion frequency, in the steps where the reversed flow
at the trailing edge has carried the last TEV back over the plate (docs/formulation.md §12). With
the knob the plate sees such a TEV through the LEVs' core. Each run is one sample of a flow that
amplifies round-off, so the test judges the four replicas as an ensemble: their mean share and
their largest |Δ²Cl|, which the default's spikes put far beyond the bounds.

    pytest -m validation tests/test_swept_tev_core_small_dt.py
"""

from __future__ import annotations

import numpy as np
import pytest

from ldvm_cosim import WakeManagement
from ldvm_cosim.validation.lev import smoothness

DT = 0.00175
REPLICAS = range(4)


@pytest.mark.validation
def test_the_knob_keeps_an_ensemble_of_replicas_clear_of_the_defaults_spikes():
    """LESP_crit 0.19, 140 nodes, far wake managed, cycles 2–4; two replicas at a time."""
    runs = smoothness([(DT, 0.19, {"plate_core_swept_tev": True}, 140, r) for r in REPLICAS],
                      wake=WakeManagement(remove_beyond=10, merge_beyond=3, merge_tolerance=1e-4))
    shares = np.array([r["cl"] for r in runs])
    largest = np.array([r["max_d2_cl"] for r in runs])
    # By default: shares 1.2, 17.2, 0.9 and 8.3 % (mean 6.9 %), largest 5.0, 85, 3.5 and 57. With the
    # knob, eight replicas measured 0.40–2.2 % (mean 0.84 %) and 0.46–16.3 (one of eight above 3).
    assert shares.mean() < 0.02, shares
    assert largest.max() < 30.0, largest
