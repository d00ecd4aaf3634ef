"""What the distances between two sampled curves share: the checks of two point sets and the compiled DTW recursion
(position and pose costs), read by :mod:`lfd.metrics.geometry`, :mod:`lfd.metrics.dtw` and
:mod:`lfd.metrics.orientation`.
"""

from __future__ import annotations

import numba
import numpy as np

from lfd.sampling._kernel import _angle


def _points(values: np.ndarray, what: str) -> np.ndarray:
    values = np.asarray(values, dtype=np.float64)
    if values.ndim == 1:
        values = values[:, None]
    if values.ndim != 2 or values.shape[0] == 0:
        raise ValueError(f"{what}: expected an array of shape (n_points, n_dims), got {values.shape}")
    if not np.isfinite(values).all():
        raise ValueError(f"{what}: has NaN or infinite values")
    return values


def _pair(a: np.ndarray, b: np.ndarray, who: str) -> tuple[np.ndarray, np.ndarray]:
    """Two finite point sets of the same dimension, or ValueError naming ``who``."""
    a, b = _points(a, f"{who}: a"), _points(b, f"{who}: b")
    if a.shape[1] != b.shape[1]:
        raise ValueError(f"{who}: a has {a.shape[1]} dimensions, b has {b.shape[1]}")
    return a, b


@numba.njit(cache=True, nogil=True)
def _dtw_score(a, b, q_a, q_b, lam):  # pragma: no cover - compiled
    """Accumulated squared cost of the optimal path, row by row over ``a`` with two rows of length n_b + 1. The cost of
    a pair is ``|a_i - b_j|^2``, plus ``(lam * angle(q_a_i, q_b_j))^2`` when orientations are given (the pose distance
    squared, :func:`lfd.metrics.pose_dtw_score`). ``q_a = q_b = None`` compiles a form without the angle term (numba
    prunes the branch), as fast as a position-only recursion."""
    n_b, n_dims = b.shape[0], b.shape[1]
    previous = np.full(n_b + 1, np.inf)
    previous[0] = 0.0
    current = np.empty(n_b + 1)
    for i in range(a.shape[0]):
        current[0] = np.inf
        for j in range(n_b):
            cost = 0.0
            for k in range(n_dims):
                diff = a[i, k] - b[j, k]
                cost += diff * diff
            if q_a is not None:
                turn = lam * _angle(q_a, i, q_b, j)
                cost += turn * turn
            current[j + 1] = cost + min(previous[j + 1], current[j], previous[j])
        previous, current = current, previous
    return previous[n_b]
