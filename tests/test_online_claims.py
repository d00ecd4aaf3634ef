"""The verdict of the policy benchmark (lfd.report.claims.policy_phase_variable) on small hand-made tables; the
interval's oracle is scipy's paired t-test (scipy.stats.ttest_rel(...).confidence_interval)."""

import numpy as np
import pytest
from scipy.stats import ttest_rel

from lfd.report.claims import KEPT, NOT_KEPT, NOT_TESTABLE, policy_phase_variable


def _rows(arc, time, success=(1.0, 0.5)):
    return ([{"policy_seed": seed, "policy_phase": "arc_length", "policy_hausdorff_truth": value,
              "policy_success": success[0]} for seed, value in enumerate(arc)]
            + [{"policy_seed": seed, "policy_phase": "time", "policy_hausdorff_truth": value,
                "policy_success": success[1]} for seed, value in enumerate(time)])


def _interval(arc, time):
    low, high = ttest_rel(np.array(time), np.array(arc)).confidence_interval(0.95)
    return f"[{low:.4g}, {high:.4g}]"


def test_arc_length_lower_on_every_seed_is_kept():
    arc, time = [0.010, 0.012, 0.011, 0.013, 0.009], [0.030, 0.034, 0.029, 0.031, 0.035]
    verdict = policy_phase_variable(_rows(arc, time))
    assert verdict.verdict == KEPT
    assert _interval(arc, time) in verdict.numbers and "arc length lower" in verdict.numbers
    assert "success rate: arc length 1, time 0.5" in verdict.numbers


def test_time_lower_is_not_kept():
    arc, time = [0.030, 0.034, 0.029, 0.031, 0.035], [0.010, 0.012, 0.011, 0.013, 0.009]
    verdict = policy_phase_variable(_rows(arc, time))
    assert verdict.verdict == NOT_KEPT and "time lower" in verdict.numbers and _interval(arc, time) in verdict.numbers


def test_differences_of_either_sign_show_no_difference():
    """One seed's gap of 0.06 does not make a claim when the others go the other way (the issue's seeds 1 and 2)."""
    arc, time = [0.062, 0.064, 0.050, 0.070, 0.055], [0.928, 0.023, 0.040, 0.060, 0.058]
    verdict = policy_phase_variable(_rows(arc, time))
    assert verdict.verdict == NOT_KEPT and "no difference shown" in verdict.numbers
    assert _interval(arc, time) in verdict.numbers


@pytest.mark.parametrize("rows", [
    _rows([0.01], [0.02]),  # one seed
    _rows([0.01, 0.02], [])[:2],  # one arm
    [{"policy_seed": 0, "policy_phase": "time"}],  # no metric
])
def test_too_little_is_not_testable(rows):
    assert policy_phase_variable(rows).verdict == NOT_TESTABLE


def test_unpaired_seeds_are_left_out():
    arc, time = [0.010, 0.012, 0.011], [0.030, 0.034, 0.029]
    rows = _rows(arc, time) + [{"policy_seed": 9, "policy_phase": "time", "policy_hausdorff_truth": 5.0,
                                "policy_success": 0.0}]
    verdict = policy_phase_variable(rows)
    assert verdict.verdict == KEPT and verdict.numbers.startswith("3 seeds") and _interval(arc, time) in verdict.numbers
