"""What the distances between two sampled curves share: the checks of two point sets, the compiled directed
Hausdorff distance and the compiled DTW recursion (position and pose costs), read by :mod:`lfd.metrics.geometry`,
:mod:`lfd.metrics.dtw` and :mod:`lfd.metrics.orientation`.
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
def _directed_hausdorff_squared(a, b):  # pragma: no cover - compiled
    """``max_i min_j |a_i - b_j|^2``, each squared distance summed over the dimensions in order.

    The scan of b for a_i stops at the first b_j closer than the largest minimum so far (a_i cannot raise it: Taha &
    Hanbury's early break), and starts where the scan for a_(i-1) ended (along a curve, next to the nearest point):
    the result is the exact maximum, whatever the order."""
    n_a, n_b, n_dims = a.shape[0], b.shape[0], a.shape[1]
    largest, start = 0.0, 0
    for i in range(n_a):
        smallest, nearest, beaten = np.inf, start, False
        for step in range(n_b):
            j = start + step
            if j >= n_b:
                j -= n_b
            dist = 0.0
            for k in range(n_dims):
                diff = a[i, k] - b[j, k]
                dist += diff * diff
            if dist < largest:
                beaten, nearest = True, j
                break
            if dist < smallest:
                smallest, nearest = dist, j
        start = nearest
        if not beaten and smallest > largest:
            largest = smallest
    return largest


#: Rows of ``a`` the DTW recursion advances together (:func:`_dtw_score`).
ROWS = 4


@numba.njit(cache=True, nogil=True)
def _pair_costs(a, i, rows, b_t, q_a, q_b, lam, cost):  # pragma: no cover - compiled
    """``cost[r, j]`` for rows ``i .. i + rows - 1`` of ``a``: ``|a_i - b_j|^2`` summed over the dimensions in order,
    plus ``(lam * angle(q_a_i, q_b_j))^2`` when orientations are given; ``b_t`` is b transposed, (n_dims, n_b), so the
    loop over j runs on contiguous memory."""
    n_dims, n_b = b_t.shape
    for r in range(rows):
        row = cost[r]
        row[:n_b] = 0.0
        for k in range(n_dims):
            a_k = a[i + r, k]
            for j in range(n_b):
                diff = a_k - b_t[k, j]
                row[j] += diff * diff
        if q_a is not None:
            for j in range(n_b):
                turn = lam * _angle(q_a, i + r, q_b, j)
                row[j] += turn * turn


@numba.njit(cache=True, nogil=True)
def _dtw_score(a, b, q_a, q_b, lam):  # pragma: no cover - compiled
    """Accumulated squared cost of the optimal path: each cell ``cost + min(up, left, diagonal)``, with one row of
    length n_b + 1 kept. The cost of a pair is ``|a_i - b_j|^2``, plus ``(lam * angle(q_a_i, q_b_j))^2`` when
    orientations are given (the pose distance squared, :func:`lfd.metrics.pose_dtw_score`). ``q_a = q_b = None``
    compiles a form without the angle term (numba prunes the branch).

    :data:`ROWS` rows of ``a`` advance together, each a column behind the one above it: row r at column j takes row
    r - 1's cell at j as it is made. One row alone waits on each cell's left neighbour; four are four independent
    chains of additions (half the time). Every cell's sum is the same, so is the result, to the bit."""
    n_a, n_b = a.shape[0], b.shape[0]
    b_t = np.ascontiguousarray(b.T)
    previous = np.full(n_b + 1, np.inf)  # the last finished row's accumulated costs, previous[j + 1] for column j
    previous[0] = 0.0
    cost = np.empty((ROWS, n_b))
    i = 0
    while i + ROWS <= n_a:
        _pair_costs(a, i, ROWS, b_t, q_a, q_b, lam, cost)
        cost_0, cost_1, cost_2, cost_3 = cost[0], cost[1], cost[2], cost[3]
        left_0, left_1, left_2, left_3, diag = np.inf, np.inf, np.inf, np.inf, previous[0]
        for j in range(n_b):
            up = previous[j + 1]
            cell_0 = cost_0[j] + min(up, left_0, diag)
            cell_1 = cost_1[j] + min(cell_0, left_1, left_0)
            cell_2 = cost_2[j] + min(cell_1, left_2, left_1)
            cell_3 = cost_3[j] + min(cell_2, left_3, left_2)
            previous[j + 1] = cell_3
            left_0, left_1, left_2, left_3, diag = cell_0, cell_1, cell_2, cell_3, up
        previous[0] = np.inf
        i += ROWS
    while i < n_a:  # the last rows, one at a time
        _pair_costs(a, i, 1, b_t, q_a, q_b, lam, cost)
        cost_0 = cost[0]
        left_0, diag = np.inf, previous[0]
        for j in range(n_b):
            up = previous[j + 1]
            left_0 = cost_0[j] + min(up, left_0, diag)
            previous[j + 1] = left_0
            diag = up
        previous[0] = np.inf
        i += 1
    return previous[n_b]
