"""The DTW warping path between two sampled curves and its cost, in memory that long recordings afford.

:func:`dtw_path` is ``tslearn.metrics.dtw_path`` (the same path, ties included, and the same cost; tested) in a
kernel compiled once and cached on disk: the accumulated costs are kept two anti-diagonals at a time (the cells
of one anti-diagonal do not depend on each other, so each is computed in vector instructions) and the choice made
at each cell is stored in 2 bits, so two 10k-sample recordings take 25 MB instead of tslearn's 0.8 GB matrix. The path
is read back from the end along the stored choices. The aligners (DBA, soft-DTW, DTW-GI, DTW/GMR) take their paths
from here.

References
----------
Müller, M. (2007). Dynamic Time Warping. In *Information Retrieval for Music and Motion*, Springer.
"""

from __future__ import annotations

import numba
import numpy as np

from lfd.metrics._kernel import _diagonal, _diagonal_costs, _pair, _reversed_t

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
    O(n_a n_b) time, about ``n_a n_b / 4`` bytes for the choices and O(n_a + n_b) numbers for the costs and
    the diagonals' offsets.
    """
    a, b = _pair(a, b, "dtw_path")
    path, cost = _dtw_path(np.ascontiguousarray(a), np.ascontiguousarray(b))
    return path, float(cost)


@numba.njit(cache=True, nogil=True)
def _dtw_path(a, b):  # pragma: no cover - compiled
    """Forward pass one anti-diagonal ``i + j = d`` at a time, then the walk back from the end.

    The cells of an anti-diagonal depend only on the two before it, not on each other, so each diagonal is a few
    loops over contiguous memory that compile to vector instructions (a row's cells wait on their left neighbour
    one by one). The pair costs and the kept diagonals are :func:`lfd.metrics._kernel._dtw_score`'s: ``b`` stored
    reversed, so that along a diagonal both curves are read forwards; the accumulated costs of the last two
    diagonals indexed by ``i + 1``, infinite where there is no cell; the start a virtual cell of cost 0 before
    (0, 0). The choices of diagonal d fill whole bytes from ``offsets[d]``, one cell in 2 bits, in the order of i.
    Every cell's cost is the sum and its choice the comparison of the row by row recursion, so the costs and the
    path are the same, to the bit. The cell loop is the twin of ``_dtw_score``'s, with the choices kept: one shared
    loop storing the choices into scratch made d_DTW 10-27 % slower, so each kernel has its own."""
    n_a, n_b = a.shape[0], b.shape[0]
    a_t, b_reversed = np.ascontiguousarray(a.T), _reversed_t(b)
    n_diagonals = n_a + n_b - 1
    offsets = np.empty(n_diagonals, dtype=np.int64)
    n_bytes = 0
    for d in range(n_diagonals):
        offsets[d] = n_bytes
        n_bytes += (_diagonal(n_a, n_b, d)[1] + 3) // 4
    choices = np.empty(n_bytes, dtype=np.uint8)
    before, last, current = np.full(n_a + 2, np.inf), np.full(n_a + 2, np.inf), np.full(n_a + 2, np.inf)
    before[0] = 0.0  # the virtual cell (-1, -1): (0, 0) steps from it diagonally
    dist = np.empty(n_a)
    codes = np.zeros(4 * ((n_a + 7) // 4), dtype=np.uint8)
    words = codes.view(np.uint32)  # four codes a word, to pack four cells a byte in one vector loop
    for d in range(n_diagonals):
        lo, length = _diagonal(n_a, n_b, d)  # the cells (i, d - i) for i from lo
        pair = dist[:length]
        _diagonal_costs(a_t, b_reversed, None, None, 0.0, d, lo, pair)
        diag, up, left = before[lo : lo + length], last[lo : lo + length], last[lo + 1 : lo + 1 + length]
        cell, code = current[lo + 1 : lo + 1 + length], codes[:length]
        for q in range(length):  # the first minimum in the order diagonal, up (a step in a), left (tslearn's argmin)
            up_wins = up[q] < diag[q]
            best = up[q] if up_wins else diag[q]
            left_wins = left[q] < best
            best = left[q] if left_wins else best
            cell[q] = pair[q] + best
            code[q] = np.uint8(_LEFT) if left_wins else np.uint8(up_wins)  # _UP is 1, _DIAG 0
        codes[length : length + 4] = 0
        packed = choices[offsets[d] : offsets[d] + (length + 3) // 4]
        for q in range(packed.shape[0]):
            word = words[q]
            packed[q] = np.uint8((word | (word >> 6) | (word >> 12) | (word >> 18)) & 0xFF)
        current[lo] = np.inf  # no cell (lo - 1, d - lo + 1): the next diagonals read it (the index past the end is
        # never written before it is read: it stays infinite)
        before, last, current = last, current, before
    path = np.empty((n_a + n_b - 1, 2), dtype=np.intp)
    i, j, k = n_a - 1, n_b - 1, n_a + n_b - 2
    path[k, 0], path[k, 1] = i, j
    while i > 0 or j > 0:
        if i == 0:  # the first row and column have one way back (tslearn's rule, whatever the costs)
            j -= 1
        elif j == 0:
            i -= 1
        else:
            d = i + j
            q = i - _diagonal(n_a, n_b, d)[0]
            code = (choices[offsets[d] + (q >> 2)] >> (2 * (q & 3))) & 3
            if code == _DIAG:
                i -= 1
                j -= 1
            elif code == _UP:
                i -= 1
            else:
                j -= 1
        k -= 1
        path[k, 0], path[k, 1] = i, j
    return path[k:].copy(), last[n_a]
