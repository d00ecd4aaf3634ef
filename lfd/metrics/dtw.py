"""The DTW warping path between two sampled curves and its cost, in memory that long recordings afford.

:func:`dtw_path` is ``tslearn.metrics.dtw_path`` (the same path, ties included, and the same cost; tested) in a
kernel compiled once and cached on disk: the accumulated costs are kept one row at a time and the choice made at
each cell is stored in 2 bits, so two 10k-sample recordings take 25 MB instead of tslearn's 0.8 GB matrix. The path
is read back from the end along the stored choices. The aligners (DBA, soft-DTW, DTW-GI, DTW/GMR) take their paths
from here.

References
----------
Müller, M. (2007). Dynamic Time Warping. In *Information Retrieval for Music and Motion*, Springer.
"""

from __future__ import annotations

import numba
import numpy as np

from lfd.metrics._kernel import _pair, _pair_costs

__all__ = ["dtw_path"]

#: Direction codes, 2 bits a cell: the predecessor of a cell on its optimal path.
_DIAG, _UP, _LEFT = 0, 1, 2


def dtw_path(a: np.ndarray, b: np.ndarray) -> tuple[np.ndarray, float]:
    """Optimal DTW path between two curves under the squared Euclidean cost, and the cost along it.

    Parameters
    ----------
    a : array, shape (n_a, n_dims)
    b : array, shape (n_b, n_dims)

    Returns
    -------
    path : array of int, shape (n_pairs, 2)
        ``(index in a, index in b)`` pairs from ``(0, 0)`` to ``(n_a - 1, n_b - 1)``: ``tslearn.metrics.dtw_path(a,
        b)[0]``. Where several predecessors of a cell cost the same, the diagonal is preferred, then the step in
        ``a`` alone, then the step in ``b`` alone (tslearn's order).
    cost : float
        Sum of ``|a_i - b_j|^2`` along the path, in the points' unit squared: ``tslearn.metrics.dtw_path(a, b)[1] **
        2`` before tslearn's square root, and :func:`lfd.metrics.dtw_score`.

    Notes
    -----
    O(n_a n_b) time, ``n_a n_b / 4`` bytes for the choices and O(n_b) floats for the costs.
    """
    a, b = _pair(a, b, "dtw_path")
    path, cost = _dtw_path(np.ascontiguousarray(a), np.ascontiguousarray(b))
    return path, float(cost)


@numba.njit(cache=True, nogil=True)
def _pack(row, choices, i):  # pragma: no cover - compiled
    """Row ``i`` of the 2-bit choices from one code a cell (``row``, zero-padded to a multiple of 4)."""
    for q in range(choices.shape[1]):
        choices[i, q] = row[4 * q] | (row[4 * q + 1] << 2) | (row[4 * q + 2] << 4) | (row[4 * q + 3] << 6)


@numba.njit(cache=True, nogil=True)
def _step(diag, up, left, dist):  # pragma: no cover - compiled
    """One cell: its accumulated cost ``dist + min(diag, up, left)`` and the code of the first minimum in that order
    (tslearn's argmin). Written as selects, not branches."""
    up_wins = up < diag
    best = up if up_wins else diag
    left_wins = left < best
    best = left if left_wins else best
    code = np.uint8(_LEFT) if left_wins else np.uint8(up_wins)  # _UP is 1, _DIAG 0; one select (nested: 4x slower)
    return dist + best, code


@numba.njit(cache=True, nogil=True)
def _dtw_path(a, b):  # pragma: no cover - compiled
    """Forward pass two rows of ``a`` at a time (row i + 1 takes row i's cell as it is made: two independent chains
    of additions, where one row alone waits on each cell's left neighbour), then the walk back from the end."""
    n_a, n_b = a.shape[0], b.shape[0]
    b_t = np.ascontiguousarray(b.T)
    n_bytes = (n_b + 3) // 4
    choices = np.empty((n_a, n_bytes), dtype=np.uint8)
    previous = np.full(n_b + 1, np.inf)  # accumulated costs of the last finished row, previous[j + 1] for column j
    previous[0] = 0.0
    dist = np.empty((2, n_b))  # the squared distances of the two rows in hand (:func:`_pair_costs`)
    dist_0, dist_1 = dist[0], dist[1]
    row_0, row_1 = np.zeros(4 * n_bytes, dtype=np.uint8), np.zeros(4 * n_bytes, dtype=np.uint8)
    i = 0
    while i + 1 < n_a:
        _pair_costs(a, i, 2, b_t, None, None, 0.0, dist)
        left_0, left_1, diag = np.inf, np.inf, previous[0]
        for j in range(n_b):
            up = previous[j + 1]
            cell_0, code_0 = _step(diag, up, left_0, dist_0[j])
            left_1, code_1 = _step(left_0, cell_0, left_1, dist_1[j])
            row_0[j], row_1[j] = code_0, code_1
            previous[j + 1] = left_1
            left_0, diag = cell_0, up
        _pack(row_0, choices, i)
        _pack(row_1, choices, i + 1)
        previous[0] = np.inf
        i += 2
    if i < n_a:  # the last row of an odd count
        _pair_costs(a, i, 1, b_t, None, None, 0.0, dist)
        left_0, diag = np.inf, previous[0]
        for j in range(n_b):
            up = previous[j + 1]
            left_0, code_0 = _step(diag, up, left_0, dist_0[j])
            row_0[j] = code_0
            previous[j + 1] = left_0
            diag = up
        _pack(row_0, choices, i)
    path = np.empty((n_a + n_b - 1, 2), dtype=np.intp)
    i, j, k = n_a - 1, n_b - 1, n_a + n_b - 2
    path[k, 0], path[k, 1] = i, j
    while i > 0 or j > 0:
        if i == 0:  # the first row and column have one way back (tslearn's rule, whatever the costs)
            j -= 1
        elif j == 0:
            i -= 1
        else:
            code = (choices[i, j >> 2] >> (2 * (j & 3))) & 3
            if code == _DIAG:
                i -= 1
                j -= 1
            elif code == _UP:
                i -= 1
            else:
                j -= 1
        k -= 1
        path[k, 0], path[k, 1] = i, j
    return path[k:].copy(), previous[n_b]
