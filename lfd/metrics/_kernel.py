"""What the distances between two sampled curves share: the checks of two point sets, the compiled directed
Hausdorff distance and the compiled DTW recursion along anti-diagonals (position and pose costs; its pair costs
serve the DTW path too), read by :mod:`lfd.metrics.geometry`, :mod:`lfd.metrics.dtw` and :mod:`lfd.metrics.orientation`.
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


#: Diagonals of at least this many cells get their 2-D and 3-D pair costs in one pass (:func:`_diagonal_costs`).
LONG_DIAGONAL = 256


@numba.njit(cache=True, nogil=True, inline="always")
def _diagonal(n_a, n_b, d):  # pragma: no cover - compiled
    """The rows ``lo .. lo + length - 1`` of the cells ``(i, d - i)`` of anti-diagonal ``d``."""
    lo = max(0, d - n_b + 1)
    return lo, min(d, n_a - 1) - lo + 1


@numba.njit(cache=True, nogil=True, inline="always")
def _diagonal_costs(a_t, b_reversed, q_a, q_b, lam, d, lo, cost):  # pragma: no cover - compiled
    """``cost[q]`` for the cells ``(lo + q, d - lo - q)`` of anti-diagonal ``d`` (``q < len(cost)``): the pair cost,
    ``|a_i - b_j|^2`` summed over the dimensions in order from 0, plus ``(lam * angle(q_a_i, q_b_j))^2`` when
    orientations are given. ``a_t`` is a transposed, ``b_reversed`` b transposed with its columns reversed
    (``b_reversed[k, n_b - 1 - j] = b[j, k]``), so that both are read forwards along the diagonal; views from index 0,
    so that every index is known to be in range and the loops vectorize."""
    n_dims, n_b = b_reversed.shape
    length = cost.shape[0]
    first = n_b - 1 - d + lo
    # the curves of the paper (LASA in 2-D, AutoLab in 3-D) in one pass over a long diagonal (the loops' set-up
    # costs more than the pass saves on diagonals of a few hundred cells)
    if n_dims == 2 and length >= LONG_DIAGONAL:
        a_0, a_1 = a_t[0, lo : lo + length], a_t[1, lo : lo + length]
        b_0, b_1 = b_reversed[0, first : first + length], b_reversed[1, first : first + length]
        for q in range(length):
            diff_0, diff_1 = a_0[q] - b_0[q], a_1[q] - b_1[q]
            cost[q] = diff_0 * diff_0 + diff_1 * diff_1  # 0 + x is x: the same sum as the general loop's
    elif n_dims == 3 and length >= LONG_DIAGONAL:
        a_0, a_1, a_2 = a_t[0, lo : lo + length], a_t[1, lo : lo + length], a_t[2, lo : lo + length]
        b_0, b_1 = b_reversed[0, first : first + length], b_reversed[1, first : first + length]
        b_2 = b_reversed[2, first : first + length]
        for q in range(length):
            diff_0, diff_1, diff_2 = a_0[q] - b_0[q], a_1[q] - b_1[q], a_2[q] - b_2[q]
            cost[q] = diff_0 * diff_0 + diff_1 * diff_1 + diff_2 * diff_2
    else:
        cost[:] = 0.0
        for k in range(n_dims):
            a_k, b_k = a_t[k, lo : lo + length], b_reversed[k, first : first + length]
            for q in range(length):
                diff = a_k[q] - b_k[q]
                cost[q] += diff * diff
    if q_a is not None:
        for q in range(length):
            turn = lam * _angle(q_a, lo + q, q_b, d - lo - q)
            cost[q] += turn * turn


@numba.njit(cache=True, nogil=True, inline="always")
def _reversed_t(b):  # pragma: no cover - compiled
    """b transposed, its columns reversed: ``out[k, n_b - 1 - j] = b[j, k]`` (:func:`_diagonal_costs`)."""
    return np.ascontiguousarray(b[::-1].T)


@numba.njit(cache=True, nogil=True)
def _dtw_score(a, b, q_a, q_b, lam):  # pragma: no cover - compiled
    """Accumulated squared cost of the optimal path: each cell ``cost + min(up, left, diagonal)``. The cost of a
    pair is ``|a_i - b_j|^2``, plus ``(lam * angle(q_a_i, q_b_j))^2`` when orientations are given (the pose
    distance squared, :func:`lfd.metrics.pose_dtw_score`). ``q_a = q_b = None`` compiles a form without the angle
    term (numba prunes the branch).

    One anti-diagonal ``i + j = d`` at a time: its cells depend on the two diagonals before it, not on each other,
    so each diagonal is a few loops over contiguous memory that compile to vector instructions (a row's cells wait
    on their left neighbour one by one). The accumulated costs of the last two diagonals are kept, indexed by
    ``i + 1`` (the index before a diagonal's first cell and the one past its last are infinite: no cell there), the
    start a virtual cell of cost 0 before (0, 0). Every cell's sum is the row by row recursion's (a minimum of three
    is the same number in any order), so is the result, to the bit."""
    n_a, n_b = a.shape[0], b.shape[0]
    a_t, b_reversed = np.ascontiguousarray(a.T), _reversed_t(b)
    before, last, current = np.full(n_a + 2, np.inf), np.full(n_a + 2, np.inf), np.full(n_a + 2, np.inf)
    before[0] = 0.0
    pair = np.empty(n_a)
    for d in range(n_a + n_b - 1):
        lo, length = _diagonal(n_a, n_b, d)
        cost = pair[:length]
        _diagonal_costs(a_t, b_reversed, q_a, q_b, lam, d, lo, cost)
        diag, up, left = before[lo : lo + length], last[lo : lo + length], last[lo + 1 : lo + 1 + length]
        cell = current[lo + 1 : lo + 1 + length]
        for q in range(length):
            best = up[q] if up[q] < diag[q] else diag[q]
            best = left[q] if left[q] < best else best
            cell[q] = cost[q] + best
        current[lo] = np.inf  # no cell (lo - 1, d - lo + 1): the next diagonals read it (the index past the end is
        # never written before it is read: it stays infinite)
        before, last, current = last, current, before
    return last[n_a]
