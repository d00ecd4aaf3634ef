"""Synchrony metrics equal direct multiSyncPy calls; the summary dict holds what SPEC §5 and the paper's T3 say."""

from __future__ import annotations

import numpy as np
import pytest
from multiSyncPy import synchrony_metrics
from scipy.signal import hilbert
from scipy.spatial.distance import directed_hausdorff
from tslearn.metrics import dtw as tslearn_dtw

from lfd.align import DBA, GMR, Alignment, Euclidean
from lfd.demos import DemoError, DemoSet
from lfd.metrics import alignment_metrics, dtw_score, entropy, l2, rho, sncsd, synchrony
from lfd.sampling import sample_set


@pytest.fixture(scope="module")
def pair() -> tuple[np.ndarray, np.ndarray]:
    rng = np.random.default_rng(5)
    u = np.linspace(0.0, 1.0, 200)
    a = np.column_stack([np.sin(4 * u), np.cos(3 * u)]) + 0.05 * rng.standard_normal((200, 2))
    b = np.column_stack([np.sin(4 * u + 0.3), np.cos(3 * u)]) + 0.05 * rng.standard_normal((200, 2))
    return a, b


def _direct(a: np.ndarray, b: np.ndarray, which: str) -> float:
    """multiSyncPy on each dimension as a (2, n) group, averaged over dimensions."""
    values = []
    for dim in range(a.shape[1]):
        data = np.stack([a[:, dim], b[:, dim]])
        if which == "rho":
            values.append(synchrony_metrics.rho(np.angle(hilbert(data)))[1])
        elif which == "entropy":
            values.append(synchrony_metrics.symbolic_entropy(data))
        else:
            values.append(np.real(synchrony_metrics.sum_normalized_csd(data)))
    return float(np.mean(values))


@pytest.mark.parametrize(("metric", "which"), [(rho, "rho"), (entropy, "entropy"), (sncsd, "sncsd")])
def test_metrics_equal_direct_multisyncpy_calls(pair, metric, which):
    a, b = pair
    assert metric(a, b) == pytest.approx(_direct(a, b, which), abs=1e-12)


def test_identical_signals_are_fully_synchronized(pair):
    a, _ = pair
    assert rho(a, a) == pytest.approx(1.0, abs=1e-12)
    assert sncsd(a, a) == pytest.approx(1.0, abs=1e-12)
    assert entropy(a, a) == pytest.approx(np.log(3), abs=0.01)  # three equal terciles, always the same symbol
    assert l2(a, a) == 0.0


def test_l2_is_the_sum_of_euclidean_norms():
    a, b = np.zeros((10, 2)), np.tile([3.0, 4.0], (10, 1))
    assert l2(a, b) == pytest.approx(50.0)


def test_different_lengths_are_resampled_on_the_normalized_index(pair):
    a, b = pair
    coarse = b[::2]  # every other sample: linear interpolation back is close but not exact
    stretched = np.column_stack([np.interp(np.linspace(0, 1, 200), np.linspace(0, 1, 100), c) for c in coarse.T])
    assert sncsd(a, coarse) == pytest.approx(_direct(a, stretched, "sncsd"), abs=1e-12)
    assert l2(coarse, a) == pytest.approx(np.linalg.norm(stretched - a, axis=1).sum())


def test_a_constant_dimension_is_left_out(pair):
    a, b = pair
    flat_a, flat_b = np.column_stack([a, np.full(200, 0.1)]), np.column_stack([b, np.full(200, 0.1)])
    for metric in (rho, entropy, sncsd):
        assert metric(flat_a, flat_b) == pytest.approx(metric(a, b), abs=1e-12)


def test_synchrony_averages_demos_against_the_barycenter(pair):
    a, b = pair
    barycenter = (a + b) / 2
    values = synchrony(np.stack([a, b]), barycenter)
    for key, which in (("rho", "rho"), ("entropy", "entropy"), ("sncsd", "sncsd")):
        expected = np.mean([_direct(a, barycenter, which), _direct(b, barycenter, which)])
        assert values[key] == pytest.approx(expected, abs=1e-12)
    assert values["l2"] == pytest.approx(np.mean([l2(a, barycenter), l2(b, barycenter)]))


@pytest.fixture(scope="module")
def wave_set() -> DemoSet:
    rng = np.random.default_rng(2)
    xs = []
    for k in range(4):
        tau = np.linspace(0.0, 1.0, 120 + 20 * k) ** (0.8 + 0.15 * k)
        xs.append(np.column_stack([tau, np.sin(np.pi * tau)]) + 0.01 * rng.standard_normal((len(tau), 2)))
    truth = np.column_stack([np.linspace(0, 1, 300), np.sin(np.pi * np.linspace(0, 1, 300))])
    return DemoSet.from_arrays(xs, name="wave", truth=truth)


@pytest.mark.parametrize("aligner", [Euclidean(n_points=100), DBA(n_points=100), GMR(n_points=100)])
def test_alignment_metrics_is_a_flat_dict_of_the_paper_metrics(aligner, wave_set):
    alignment = aligner.fit(wave_set)
    values = alignment_metrics(alignment, wave_set)
    assert set(values) == {"rho", "entropy", "sncsd", "l2", "hausdorff", "dtw", "truth_hausdorff", "truth_dtw"}
    assert all(isinstance(value, float) and np.isfinite(value) for value in values.values())
    # T2 (default): each demo on its own normalized time, 1000 points, against the barycenter stretched to 1000
    # the grids written out with np.interp (not lfd's common_grid / stretch)
    demos = np.stack([np.column_stack([np.interp(np.linspace(d.t[0], d.t[-1], 1000), d.t, c) for c in d.x.T])
                      for d in wave_set])
    index = np.linspace(0, 1, len(alignment.barycenter))
    barycenter = np.column_stack([np.interp(np.linspace(0, 1, 1000), index, c) for c in alignment.barycenter.T])
    assert demos.shape == (4, 1000, 2)
    for key in ("rho", "entropy", "sncsd"):
        expected = np.mean([_direct(demo, barycenter, key) for demo in demos])
        assert values[key] == pytest.approx(expected, abs=1e-12)
    assert values["l2"] == pytest.approx(np.mean([np.linalg.norm(demo - barycenter, axis=1).sum() for demo in demos]))
    # the method's aligned copies on request
    aligned = alignment_metrics(alignment, wave_set, against="aligned", n_points=None)
    expected = synchrony(alignment.aligned, alignment.barycenter)
    assert {key: aligned[key] for key in expected} == expected
    # T3's d_H and d_DTW: the barycenter against each demonstration as given to the aligner, averaged
    def scipy_hausdorff(a, b):
        return max(directed_hausdorff(a, b)[0], directed_hausdorff(b, a)[0])

    bary = alignment.barycenter
    assert values["hausdorff"] == pytest.approx(np.mean([scipy_hausdorff(bary, d.x) for d in wave_set]))
    assert values["dtw"] == pytest.approx(np.mean([tslearn_dtw(bary, d.x) ** 2 for d in wave_set]))
    assert values["truth_hausdorff"] == pytest.approx(scipy_hausdorff(bary, wave_set.truth))
    assert values["truth_dtw"] == pytest.approx(tslearn_dtw(bary, wave_set.truth) ** 2)
    no_truth = alignment_metrics(alignment, wave_set.replace_demos(wave_set.demos, truth=None))
    assert "truth_hausdorff" not in no_truth and "truth_dtw" not in no_truth


def test_dtw_warped_copies_score_better_than_the_demos_themselves(wave_set):
    """Why the T2 reading matters: DBA's copies are warped onto its barycenter, the demos are not."""
    alignment = DBA(n_points=100).fit(wave_set)
    demos = alignment_metrics(alignment, wave_set)
    aligned = alignment_metrics(alignment, wave_set, against="aligned")
    assert aligned["l2"] < 0.5 * demos["l2"]


def test_after_spatial_sampling_demos_are_compared_on_arc_length():
    """One path, other timing laws: on normalized arc length every demo is the barycenter, on time it is not."""
    u = np.linspace(0.0, 1.0, 400)
    xs = [np.column_stack([tau, np.sin(np.pi * tau)]) for tau in (u, u**2, u**0.5)]
    raw = DemoSet.from_arrays(xs, name="timing")
    sampled = sample_set(raw, delta=0.005)
    arc = alignment_metrics(Euclidean(n_points=200).fit(sampled), sampled)
    time = alignment_metrics(Euclidean(n_points=200).fit(raw), raw)
    assert arc["l2"] < 0.05 * time["l2"] and arc["sncsd"] > time["sncsd"]


def test_alignment_metrics_refuses_an_unknown_reading(wave_set):
    with pytest.raises(ValueError, match="against must be one of"):
        alignment_metrics(Euclidean().fit(wave_set), wave_set, against="warped")


def test_alignment_metrics_refuses_a_foreign_set(wave_set):
    alignment = Alignment(barycenter=np.zeros((5, 2)), aligned=np.zeros((2, 5, 2)), method="test")
    with pytest.raises(DemoError, match="2 aligned demos but set 'wave' has 4"):
        alignment_metrics(alignment, wave_set)


@pytest.mark.parametrize(("n_a", "n_b", "n_dims"), [(1, 4, 1), (37, 90, 2), (120, 80, 3), (2, 9, 2), (3, 5, 3),
                                                    (5, 7, 2), (6, 1, 1), (7, 12, 3), (9, 9, 2), (300, 700, 2),
                                                    (640, 290, 3), (400, 400, 4)])
def test_dtw_score_equals_tslearn_squared(n_a, n_b, n_dims):
    """One cell, one row or column, short diagonals, and diagonals past the kernel's one-pass length (256 cells,
    2-D and 3-D, and the general loop in 4-D), against tslearn's recursion."""
    from tslearn.metrics import dtw

    rng = np.random.default_rng(n_a)
    a, b = rng.standard_normal((n_a, n_dims)), rng.standard_normal((n_b, n_dims))
    assert dtw_score(a, b) == pytest.approx(dtw(a, b) ** 2, rel=1e-12)
    assert dtw_score(a, a) == 0.0


@pytest.mark.parametrize(("n_a", "n_b", "n_dims"), [(1, 4, 1), (37, 90, 2), (120, 80, 3)])
def test_dtw_score_root_form_equals_tslearn(n_a, n_b, n_dims):
    """The root form is what tslearn.metrics.dtw returns (the paper's T3 magnitudes), in both argument orders."""
    from tslearn.metrics import dtw

    rng = np.random.default_rng(n_b)
    a, b = rng.standard_normal((n_a, n_dims)), 3.0 * rng.standard_normal((n_b, n_dims))
    assert dtw_score(a, b, root=True) == pytest.approx(dtw(a, b), rel=1e-12)
    assert dtw_score(b, a, root=True) == pytest.approx(dtw(b, a), rel=1e-12)
    assert dtw_score(a, a, root=True) == 0.0
