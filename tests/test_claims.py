"""Each claim function on small hand-made tables: kept, not kept, mixed and not testable here (never judged on part
of its data).

The oracle is the hand-made table itself: its numbers are chosen so that the verdict is known before the code runs;
the p-values quoted in the numbers are scipy's paired t-test on the same pairs.
"""

from __future__ import annotations

import json

import pandas as pd
import pytest
from scipy.stats import ttest_rel

from lfd.report.claims import (
    KEPT,
    MIXED,
    NOT_KEPT,
    NOT_TESTABLE,
    QUOTES,
    T3_ORDER,
    f1b_more_demos,
    f6b_components,
    f7b_dtw_direction,
    f7b_finer,
    f7b_premise,
    t2_all_cells,
    t2_cell,
    t3_order,
)


def _values(rows: list[dict]) -> pd.DataFrame:
    return pd.DataFrame(rows)


def _t2(time: dict[str, list[float]], arc: dict[str, list[float]], metric: str = "rho", method: str = "gmr"):
    """Per-demo values of ``metric`` by shape in each domain."""
    rows = []
    for domain, shapes in (("time", time), ("arc_length", arc)):
        for group, demos in shapes.items():
            rows += [{"method": method, "domain": domain, "group": group, "demo": i, "metric": metric, "value": v}
                     for i, v in enumerate(demos)]
    return _values(rows)


def test_t2_cell_kept_when_arc_length_is_better_on_the_mean_over_demos():
    values = _t2({"A": [0.90, 0.92], "B": [0.95]}, {"A": [0.97, 0.99], "B": [0.96]})
    verdict = t2_cell(values, "gmr", "rho")
    assert verdict.verdict == KEPT
    assert "time 0.9233" in verdict.numbers and "arc length 0.9733" in verdict.numbers


def test_t2_cell_lower_is_better_for_entropy_and_l2():
    values = _t2({"A": [1.2, 1.3]}, {"A": [1.25, 1.35]}, metric="entropy")
    assert t2_cell(values, "gmr", "entropy").verdict == NOT_KEPT
    values = _t2({"A": [90.0]}, {"A": [60.0]}, metric="l2")
    assert t2_cell(values, "gmr", "l2").verdict == KEPT


def test_t2_cell_short_of_a_shape_in_one_domain_is_not_testable():
    # shape B ran only in time: the cell is short of one of its shapes, so it gets no verdict
    values = _t2({"A": [0.99], "B": [0.10]}, {"A": [0.98]})
    verdict = t2_cell(values, "gmr", "rho")
    assert verdict.verdict == NOT_TESTABLE and "arc length 1 of 2" in verdict.numbers
    # and a shape the runs expect but no row has (a cut sweep)
    full = _t2({"A": [0.9]}, {"A": [0.99]})
    assert t2_cell(full, "gmr", "rho").verdict == KEPT
    assert t2_cell(full, "gmr", "rho", groups=["A", "B"]).verdict == NOT_TESTABLE


def test_t2_cell_with_one_domain_only_is_not_testable():
    assert t2_cell(_t2({"A": [0.9]}, {}), "gmr", "rho").verdict == NOT_TESTABLE
    assert t2_cell(_t2({"A": [0.9]}, {"A": [0.99]}), "dba", "rho").verdict == NOT_TESTABLE


def _t2_cells(entropy_dba: tuple[float, float], entropy_gmr: tuple[float, float] = (1.3, 1.2)) -> pd.DataFrame:
    return pd.concat([_t2({"A": [0.9]}, {"A": [0.99]}, "rho", method) for method in ("gmr", "dba")]
                     + [_t2({"A": [entropy_gmr[0]]}, {"A": [entropy_gmr[1]]}, "entropy", "gmr"),
                        _t2({"A": [entropy_dba[0]]}, {"A": [entropy_dba[1]]}, "entropy", "dba")])


def test_t2_all_cells_kept_mixed_and_not_kept():
    assert t2_all_cells(_t2_cells((1.3, 1.2)), ["gmr", "dba"], ["rho", "entropy"]).verdict == KEPT
    mixed = t2_all_cells(_t2_cells((1.2, 1.3)), ["gmr", "dba"], ["rho", "entropy"])
    assert mixed.verdict == MIXED and "3 of 4" in mixed.numbers and "dba/entropy" in mixed.numbers
    worse = pd.concat([_t2({"A": [0.99]}, {"A": [0.9]}, "rho", "gmr"), _t2({"A": [1.2]}, {"A": [1.3]}, "entropy")])
    verdict = t2_all_cells(worse, ["gmr"], ["rho", "entropy"])
    assert verdict.verdict == NOT_KEPT and "0 of 2" in verdict.numbers


def test_t2_all_cells_gives_no_verdict_without_every_cell_and_every_shape():
    values = _t2_cells((1.2, 1.3))  # one cell losing, but one is missing: no verdict at all
    cut = values[~((values["method"] == "dba") & (values["metric"] == "rho"))]
    verdict = t2_all_cells(cut, ["gmr", "dba"], ["rho", "entropy"])
    assert verdict.verdict == NOT_TESTABLE and "dba/rho" in verdict.numbers
    assert t2_all_cells(_t2_cells((1.3, 1.2)), ["gmr", "dba"], ["rho", "entropy"], groups=["A", "B"]).verdict \
        == NOT_TESTABLE


def _t3(means: dict[str, float], column: str = "hausdorff_recordings") -> pd.DataFrame:
    """Two demos per pipeline around the given means (one symbol)."""
    rows = []
    for label, mean in means.items():
        rows += [{"label": label, "group": "17", "demo": i, "metric": column, "value": mean + offset}
                 for i, offset in enumerate((-0.001, 0.001))]
    return _values(rows)


def test_t3_order_kept_in_the_paper_order():
    values = _t3({"TIME/GMR": 0.024, "DTW/GMR": 0.021, "SS/GMR": 0.020, "SS/DTAN": 0.009})
    verdict = t3_order(values, "hausdorff")
    assert verdict.verdict == KEPT and "TIME/GMR 0.024" in verdict.numbers


def test_t3_order_not_kept_names_the_broken_pair():
    values = _t3({"TIME/GMR": 0.016, "DTW/GMR": 0.009, "SS/GMR": 0.010, "SS/DTAN": 0.009})
    verdict = t3_order(values, "hausdorff")
    assert verdict.verdict == NOT_KEPT
    assert "DTW/GMR (0.009) <= SS/GMR (0.01)" in verdict.numbers


def test_t3_order_is_decided_on_each_metric_and_reference_separately():
    values = pd.concat([_t3({"TIME/GMR": 4, "DTW/GMR": 3, "SS/GMR": 2, "SS/DTAN": 1}, "dtw_recordings"),
                        _t3({"TIME/GMR": 1, "DTW/GMR": 2, "SS/GMR": 3, "SS/DTAN": 4}, "dtw_ss")])
    assert t3_order(values, "dtw").verdict == KEPT
    assert t3_order(values, "dtw", reference="ss").verdict == NOT_KEPT
    assert t3_order(values, "hausdorff").verdict == NOT_TESTABLE


def test_t3_order_with_a_pipeline_or_a_group_missing_is_not_testable_even_if_the_rest_is_in_order():
    values = _t3({label: value for label, value in zip(T3_ORDER[:3], (3.0, 2.0, 1.0), strict=True)})
    verdict = t3_order(values, "hausdorff")
    assert verdict.verdict == NOT_TESTABLE and "SS/DTAN" in verdict.numbers
    values = _t3({"TIME/GMR": 4, "DTW/GMR": 3, "SS/GMR": 2, "SS/DTAN": 1})
    extra = _values([{"label": "TIME/GMR", "group": "18", "demo": 0, "metric": "hausdorff_recordings", "value": 9}])
    verdict = t3_order(pd.concat([values, extra]), "hausdorff")
    assert verdict.verdict == NOT_TESTABLE and "DTW/GMR (1 of 2 groups)" in verdict.numbers


# F7b: three parts, each on its own: the premise (delta* < fixed delta), d_H lower, d_DTW higher

def _f7b(fixed_delta: float, deltas: list[float], metric: str = "hausdorff_recordings",
         fixed: list[float] = (), optimal: list[float] = ()) -> pd.DataFrame:
    rows = [{"label": "SS/GMR", "run": "a", "group": "17", "demo": i, "metric": metric, "value": v,
             "resample.delta": fixed_delta, "resample_delta": json.dumps([fixed_delta] * len(deltas))}
            for i, v in enumerate(fixed or [1.0] * len(deltas))]
    rows += [{"label": "SS*/GMR", "run": "b", "group": "17", "demo": i, "metric": metric, "value": v,
              "resample.delta": float("nan"), "resample_delta": json.dumps(deltas)}
             for i, v in enumerate(optimal or [1.0] * len(deltas))]
    return _values(rows)


@pytest.mark.parametrize(("deltas", "expected", "count"), [
    ([0.004, 0.0045, 0.003], KEPT, "smaller on 3 of 3"),
    ([0.006, 0.0051, 0.0075], NOT_KEPT, "smaller on 0 of 3"),
    ([0.0049, 0.006, 0.0076], MIXED, "smaller on 1 of 3"),
])
def test_f7b_premise_compares_every_demo_delta_with_the_fixed_delta(deltas, expected, count):
    verdict = f7b_premise(_f7b(0.005, deltas))
    assert verdict.verdict == expected and count in verdict.numbers
    assert verdict.quote == QUOTES["f7b_premise"]


def test_f7b_premise_without_the_optimal_rows_is_not_testable():
    values = _f7b(0.005, [0.004, 0.004])
    assert f7b_premise(values[values["label"] == "SS/GMR"]).verdict == NOT_TESTABLE


FIXED = [0.010, 0.012, 0.011, 0.013]


@pytest.mark.parametrize(("optimal", "expected"), [
    ([0.009, 0.010, 0.0105, 0.011], KEPT),       # lower on every demo
    ([0.011, 0.0125, 0.012, 0.014], NOT_KEPT),   # higher on every demo
    ([0.009, 0.013, 0.010, 0.0135], MIXED),      # lower on two of four
])
def test_f7b_finer_d_h_demo_by_demo(optimal, expected):
    verdict = f7b_finer(_f7b(0.005, [0.004] * 4, fixed=FIXED, optimal=optimal))
    assert verdict.verdict == expected
    p = ttest_rel(FIXED, optimal).pvalue
    assert f"p = {p:.2g}" in verdict.numbers and verdict.quote == QUOTES["f7b_finer"]


@pytest.mark.parametrize(("optimal", "expected"), [
    ([0.011, 0.0125, 0.012, 0.014], KEPT),       # higher on every demo, as the paper says
    ([0.009, 0.010, 0.0105, 0.011], NOT_KEPT),   # lower on every demo
    ([0.009, 0.013, 0.010, 0.0135], MIXED),
])
def test_f7b_dtw_direction_demo_by_demo(optimal, expected):
    values = _f7b(0.005, [0.004] * 4, metric="dtw_own", fixed=FIXED, optimal=optimal)
    assert f7b_dtw_direction(values).verdict == expected
    assert f7b_dtw_direction(values, reference="recordings").verdict == NOT_TESTABLE  # no such column


def test_f7b_on_different_demos_is_not_testable():
    values = _f7b(0.005, [0.004] * 4, fixed=FIXED, optimal=[0.009, 0.010, 0.0105, 0.011])
    assert f7b_finer(values[(values["label"] == "SS/GMR") | (values["demo"] < 3)]).verdict == NOT_TESTABLE


# F6b: effect size of G > 5 over G = 5 with a paired test over the demos

BASE = [1.00, 1.10, 0.90, 1.05, 0.95, 1.00]


def _f6b(by_label: dict[str, dict[int, list[float]]], metrics=("hausdorff_recordings", "dtw_recordings")):
    return _values([{"label": label, "align.n_components": g, "group": "17", "demo": i, "metric": metric, "value": v}
                    for label, by_g in by_label.items() for g, demos in by_g.items() for i, v in enumerate(demos)
                    for metric in metrics])


def _scaled(factors: list[float]) -> list[float]:
    return [base * factor for base, factor in zip(BASE, factors, strict=True)]


SMALL = _scaled([0.97, 0.98, 0.96, 0.99, 0.97, 0.98])  # 2.5 % better on every demo: significant, but small
LARGE = _scaled([0.70, 0.72, 0.69, 0.71, 0.73, 0.70])  # 29 % better on every demo
NOISY = _scaled([0.40, 1.50, 0.50, 1.40, 0.45, 1.10])  # 11 % better on the mean, not consistently: p > 0.05


def test_f6b_kept_when_larger_g_gains_little():
    verdict = f6b_components(_f6b({"SS/GMR": {2: _scaled([1.5] * 6), 5: BASE, 8: SMALL, 12: SMALL}}))
    assert verdict.verdict == KEPT and verdict.quote == QUOTES["f6b"]
    assert "+2.5% at G = 8 (better on 6 of 6 demos" in verdict.numbers


def test_f6b_a_large_gain_the_paired_test_cannot_tell_from_noise_is_minimal():
    p = ttest_rel(BASE, NOISY).pvalue
    assert p > 0.05
    verdict = f6b_components(_f6b({"SS/GMR": {5: BASE, 12: NOISY}}))
    assert verdict.verdict == KEPT and f"p = {p:.2g}" in verdict.numbers


def test_f6b_not_kept_and_mixed():
    assert f6b_components(_f6b({"SS/GMR": {5: BASE, 12: LARGE}})).verdict == NOT_KEPT
    verdict = f6b_components(_f6b({"SS/GMR": {5: BASE, 12: SMALL}, "DTW/GMR": {5: BASE, 12: LARGE}}))
    assert verdict.verdict == MIXED and "DTW/GMR hausdorff_recordings: +29.1% at G = 12" in verdict.numbers


def test_f6b_threshold_is_a_parameter():
    values = _f6b({"SS/GMR": {5: BASE, 12: SMALL}})
    assert f6b_components(values).verdict == KEPT
    assert f6b_components(values, small_gain=0.02).verdict == NOT_KEPT


def test_f6b_without_g_above_five_or_a_cell_is_not_testable():
    values = _f6b({"SS/GMR": {2: BASE, 5: BASE}})
    assert f6b_components(values).verdict == NOT_TESTABLE
    assert f6b_components(values.drop(columns="align.n_components")).verdict == NOT_TESTABLE
    one_metric = _f6b({"SS/GMR": {5: BASE, 12: SMALL}}, metrics=("hausdorff_recordings",))  # d_DTW missing
    assert f6b_components(one_metric).verdict == NOT_TESTABLE


# F1b: error to the true path against D over several seeds (groups)

def _f1b(by_label: dict[str, dict[int, list[float]]]) -> pd.DataFrame:
    """label -> D -> the error of each seed (one group per seed, one value per group)."""
    return _values([{"label": label, "n_demos": d, "group": f"seed-{seed}", "demo": float("nan"),
                     "metric": "truth_hausdorff", "value": error}
                    for label, by_d in by_label.items() for d, errors in by_d.items()
                    for seed, error in enumerate(errors)])


FALLING = {1: [0.050, 0.055, 0.048], 3: [0.030, 0.034, 0.031], 9: [0.020, 0.022, 0.019]}
RISING = {1: [0.020, 0.022, 0.019], 3: [0.030, 0.034, 0.031], 9: [0.050, 0.055, 0.048]}


def test_f1b_kept_when_the_error_falls_with_more_demos_on_every_seed():
    verdict = f1b_more_demos(_f1b({"SS/GMR": FALLING, "TIME/GMR": FALLING}))
    assert verdict.verdict == KEPT and verdict.quote == QUOTES["f1b"]
    p = ttest_rel(FALLING[1], FALLING[9]).pvalue
    assert f"lower on 3 of 3 seeds, p = {p:.2g}" in verdict.numbers


def test_f1b_not_kept_and_mixed():
    assert f1b_more_demos(_f1b({"SS/GMR": RISING})).verdict == NOT_KEPT
    verdict = f1b_more_demos(_f1b({"SS/GMR": FALLING, "TIME/GMR": RISING}))
    assert verdict.verdict == MIXED and "TIME/GMR: D = 1 0.02033 -> D = 9 0.051" in verdict.numbers


@pytest.mark.parametrize("by_d", [{3: [0.02, 0.03]}, {1: [0.05], 9: [0.01]}, {1: [0.05, 0.04], 9: [0.01]}])
def test_f1b_with_one_d_one_seed_or_a_seed_missing_is_not_testable(by_d):
    assert f1b_more_demos(_f1b({"SS/GMR": by_d})).verdict == NOT_TESTABLE
    assert f1b_more_demos(_values([])).verdict == NOT_TESTABLE
