"""Metric inputs that no other test gives: 1-D series, and a true orientation path recorded on the other sign.

Oracles: brute-force numpy (the Hausdorff definition), the DTW recursion written out, and scipy's Rotation for rotation
angles.
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from lfd.align.base import Alignment
from lfd.demos import Demo, DemoSet
from lfd.metrics import dtw_score, hausdorff
from lfd.metrics.orientation import orientation_metrics


@pytest.fixture(scope="module")
def series():
    rng = np.random.default_rng(3)
    return rng.normal(size=7), rng.normal(size=5) + 0.3


def test_hausdorff_of_1d_series_is_that_of_their_n_by_1_forms(series):
    a, b = series
    gaps = np.abs(a[:, None] - b[None, :])
    expected = max(gaps.min(axis=1).max(), gaps.min(axis=0).max())
    assert hausdorff(a, b) == pytest.approx(expected, rel=1e-15)
    assert hausdorff(a, b) == hausdorff(a[:, None], b[:, None]) == hausdorff(a, b[:, None])


def _dtw_squared(a: np.ndarray, b: np.ndarray) -> float:
    """The DTW recursion written out (Mueller 2007, eq. 4.5): D[i, j] = c(i, j) + min(D[i-1, j], D[i, j-1],
    D[i-1, j-1]), the cost squared Euclidean; tslearn's dtw is its square root (no compilation for six numbers)."""
    total = np.full((len(a) + 1, len(b) + 1), np.inf)
    total[0, 0] = 0.0
    for i in range(1, len(a) + 1):
        for j in range(1, len(b) + 1):
            total[i, j] = (a[i - 1] - b[j - 1]) ** 2 + min(total[i - 1, j], total[i, j - 1], total[i - 1, j - 1])
    return float(total[-1, -1])


def test_dtw_score_of_1d_series_is_that_of_their_n_by_1_forms(series):
    a, b = series
    expected = _dtw_squared(a, b)
    assert dtw_score(a, b) == pytest.approx(expected, rel=1e-12)
    assert dtw_score(a, b) == dtw_score(a[:, None], b[:, None])
    assert dtw_score(a, b, root=True) == pytest.approx(np.sqrt(expected), rel=1e-12)


def _angles(q_a: np.ndarray, q_b: np.ndarray) -> np.ndarray:
    """Rotation angle between every pair, (n_a, n_b), by scipy."""
    a, b = Rotation.from_quat(q_a), Rotation.from_quat(q_b)
    return np.array([(a[i] * b.inv()).magnitude() for i in range(len(a))])


@pytest.mark.parametrize("truth_sign", ["negated", "alternating"])
def test_worst_angle_location_with_the_truth_on_the_other_sign(truth_sign):
    """The worst barycenter sample (an outlier off the true path) is located at its nearest true sample."""
    truth_r = Rotation.from_rotvec(np.linspace(0.0, 1.0, 21)[:, None] * np.array([0.0, 0.0, 1.0]))
    truth_q = truth_r.as_quat()
    signs = -np.ones(21) if truth_sign == "negated" else (-1.0) ** np.arange(21)
    recorded_truth = truth_q * signs[:, None]
    bary_r = Rotation.from_rotvec(np.linspace(0.0, 1.0, 11)[:, None] * np.array([0.0, 0.0, 1.0]))
    bary_q = bary_r.as_quat()
    bary_q[7] = (Rotation.from_rotvec([0.5, 0.0, 0.0]) * bary_r[7]).as_quat()  # 0.5 rad off the path, near 0.7
    truth_x = np.column_stack([np.linspace(0.0, 1.0, 21), np.zeros(21), np.zeros(21)])
    demos = DemoSet((Demo(t=np.linspace(0.0, 1.0, 21), x=truth_x, q=truth_q, label="d0"),), name="g",
                    truth=truth_x, truth_q=recorded_truth)
    alignment = Alignment(barycenter=truth_x[::2], aligned=truth_x[None, ::2], method="test", barycenter_q=bary_q)
    out = orientation_metrics(alignment, demos, lam=0.1)
    angles = _angles(bary_q, truth_q)
    to_truth, from_truth = angles.min(axis=1), angles.min(axis=0)
    assert to_truth.max() > from_truth.max()  # the worst is the barycenter's outlier, as built
    worst = int(np.argmin(angles[int(np.argmax(to_truth))]))
    assert out["truth_angle_worst_at"] == pytest.approx(worst / 20, abs=1e-12)
    assert worst == 14  # sample 7 of the barycenter sits at 0.7 rad, true sample 14
    assert out["truth_angle_hausdorff"] == pytest.approx(max(to_truth.max(), from_truth.max()), abs=1e-9)
    assert out["truth_angle_mean"] == pytest.approx(0.5 * (to_truth.mean() + from_truth.mean()), abs=1e-9)
