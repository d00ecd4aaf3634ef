"""lfd's cached DTW-family kernels against tslearn's own functions (the oracle): the DTW path and cost, DBA's
assignment and update, the soft-DTW objective and gradient. Random ragged inputs; integer-valued ones make ties."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays
from tslearn.barycenters.dba import _mm_assignment, _mm_update_barycenter, _mm_valence_warping
from tslearn.barycenters.softdtw import _acc_softdtw_func
from tslearn.metrics import dtw_path as tslearn_dtw_path
from tslearn.utils import to_time_series_dataset

from lfd.align.dba import assign, update
from lfd.align.softdtw import objective
from lfd.metrics.dtw import dtw_path


@st.composite
def ragged_series(draw, n_series: int | None = None, max_length: int = 30):
    """``n_series`` (else 1 to 5) series of 1 to ``max_length`` samples in one dimension count (1 to 3): real values,
    or integers in 0..2 (many exact ties between cells)."""
    n_dims = draw(st.integers(1, 3))
    count = n_series if n_series is not None else draw(st.integers(1, 5))
    ties = draw(st.booleans())
    elements = st.integers(0, 2).map(float) if ties else st.floats(-10.0, 10.0, allow_nan=False, width=64)
    return [
        draw(arrays(np.float64, (draw(st.integers(1, max_length)), n_dims), elements=elements)) for _ in range(count)
    ]


def _pairs(path) -> list[list[int]]:
    return [[int(i), int(j)] for i, j in path]


@settings(max_examples=100, deadline=None)
@given(ragged_series(n_series=2, max_length=40))
def test_dtw_path_equals_tslearn_ties_included(pair):
    a, b = pair
    path, cost = dtw_path(a, b)
    reference, distance = tslearn_dtw_path(a, b)
    assert _pairs(path) == _pairs(reference)
    assert path.dtype == np.intp and path.shape == (len(reference), 2)
    assert abs(np.sqrt(cost) - distance) <= 1e-10 * max(1.0, distance)


@pytest.mark.parametrize(("n_a", "n_b"), [(1, 1), (1, 9), (9, 1), (301, 257), (256, 300)])
def test_dtw_path_equals_tslearn_on_random_walks(n_a, n_b):
    """One cell, one row, one column, and curves longer either way: anti-diagonals that grow, run full and shrink,
    their choices filling whole and partial bytes."""
    rng = np.random.default_rng(n_a + n_b)
    a, b = np.cumsum(rng.standard_normal((n_a, 3)), axis=0), np.cumsum(rng.standard_normal((n_b, 3)), axis=0)
    path, cost = dtw_path(a, b)
    reference, distance = tslearn_dtw_path(a, b)
    assert _pairs(path) == _pairs(reference)
    assert np.sqrt(cost) == pytest.approx(distance, rel=1e-12)


def test_dtw_path_equals_tslearn_where_costs_overflow():
    """Costs past the float range are all infinite, every cell a tie: the borders still lead back to (0, 0)."""
    a = np.array([[1e200], [-1e200], [1e200]])
    b = np.array([[-1e200], [1e200], [0.0], [1e200]])
    path, cost = dtw_path(a, b)
    reference, distance = tslearn_dtw_path(a, b)
    assert _pairs(path) == _pairs(reference)
    assert cost == np.inf and distance == np.inf


def test_dtw_path_names_itself_on_bad_input():
    with pytest.raises(ValueError, match="dtw_path: a has 2 dimensions, b has 3"):
        dtw_path(np.zeros((4, 2)), np.zeros((5, 3)))
    with pytest.raises(ValueError, match="dtw_path: b: has NaN"):
        dtw_path(np.zeros((4, 2)), np.full((5, 2), np.nan))


@settings(max_examples=50, deadline=None)
@given(ragged_series(), st.integers(1, 30), st.data())
def test_dba_assignment_and_update_equal_tslearn(series, n_points, data):
    n_dims = series[0].shape[1]
    barycenter = data.draw(arrays(np.float64, (n_points, n_dims), elements=st.integers(0, 2).map(float)))
    padded = to_time_series_dataset(series)  # tslearn's ragged form: NaN after each series' end
    weights = np.ones(len(series))
    reference_paths, reference_cost = _mm_assignment(padded, barycenter, weights)
    valence, warping = _mm_valence_warping(reference_paths, n_points, weights)
    reference = _mm_update_barycenter(padded, valence, warping)
    paths, cost = assign(series, barycenter)
    assert [_pairs(path) for path in paths] == [_pairs(path) for path in reference_paths]
    assert abs(cost - reference_cost) <= 1e-10 * max(1.0, reference_cost)
    np.testing.assert_allclose(update(series, paths, n_points), reference, rtol=0, atol=1e-10)


@settings(max_examples=40, deadline=None)
@given(ragged_series(), st.integers(1, 25), st.sampled_from([0.01, 0.1, 1.0]), st.data())
def test_softdtw_objective_and_gradient_equal_tslearn(series, n_points, gamma, data):
    n_dims = series[0].shape[1]
    flat = data.draw(arrays(np.float64, n_points * n_dims, elements=st.floats(-10.0, 10.0, width=64)))
    value, gradient = objective(flat, series, gamma)
    reference_value, reference_gradient = _acc_softdtw_func(flat, series, np.ones(len(series)), gamma)
    assert abs(value - reference_value) <= 1e-10 * max(1.0, abs(reference_value))
    np.testing.assert_allclose(gradient, reference_gradient, rtol=1e-10, atol=1e-10)
