"""The heavy LEV-shedding case converges with the time step as an ensemble; in the St 0.45 case
one run's stated standard error matches the replicas' spread; and the time-step rule of
ldvm_cosim.advice holds in both (validation suite: pytest -m validation). Replicas 1e-9 rad apart,
compared as ensembles, never one run against another."""

import math

import numpy as np
import pytest

from ldvm_cosim.validation.lev import ensemble


@pytest.mark.validation
def test_heavy_case_ensemble_means_agree_between_dt_0015_and_00075_and_replicas_agree():
    coarse, fine = ensemble([("heavy", 0.015, {}), ("heavy", 0.0075, {})], replicas=4, cycles=7)
    for j in (0, 1):  # CT, CP
        diff = abs(coarse.mean[j] - fine.mean[j])
        se = math.hypot(coarse.stderr[j], fine.stderr[j])
        assert diff <= 0.03 * abs(fine.mean[j]) or diff <= 2 * se, (j, coarse.mean, fine.mean, se)
    for e in (coarse, fine):
        assert np.all(e.spread[:2] <= 0.02), (e.dt, e.spread)
        assert np.all((e.runs[:, 2] > 0) & (e.runs[:, 2] < 1))


@pytest.mark.validation
def test_one_runs_stated_stderr_matches_the_replica_spread_in_the_st045_case():
    # The spread there is about 2 % of the 6-cycle means; if it is the flow's cycle-to-cycle
    # variability, the standard error a single run states from its own cycles predicts it.
    (e,) = ensemble([("st045", 0.0075, {})], replicas=8, cycles=8, first=3)
    ratio = e.std / e.run_stderr
    assert np.all(np.isfinite(e.stated))
    assert np.all((ratio[:2] > 0.6) & (ratio[:2] < 1.0 / 0.6)), (ratio, e.spread, e.run_stderr)


@pytest.mark.validation
def test_the_time_step_rule_that_the_advice_gives_holds_in_both_lev_cases():
    # ldvm_cosim.advice tells LEV runs to take dt <= LEV_DT_FOR_MEANS where 2 % matters: at that
    # step the ensemble means of both measured cases must be within 2 % (or 2 standard errors) of
    # the means at dt 0.005.
    from ldvm_cosim.advice import LEV_DT_FOR_MEANS

    for case, cycles, first in (("heavy", 7, 2), ("st045", 8, 3)):
        at_rule, finer = ensemble([(case, LEV_DT_FOR_MEANS, {}), (case, 0.005, {})], replicas=4, cycles=cycles,
                                  first=first)
        for j in (0, 1):  # CT, CP
            diff = abs(at_rule.mean[j] - finer.mean[j])
            se = math.hypot(at_rule.stderr[j], finer.stderr[j])
            assert diff <= 0.02 * abs(finer.mean[j]) or diff <= 2 * se, (case, j, at_rule.mean, finer.mean, se)
