"""Geometric distances between two sampled curves: Hausdorff distance and DTW score (SPEC §5); the pose form of the
DTW score adds the rotation angle of pose spatial sampling (``lfd.sampling._kernel._angle``). The checks of two
point sets, the compiled directed Hausdorff distance and the compiled DTW recursion, which the DTW path and the pose
DTW score share, are in :mod:`lfd.metrics._kernel`.

References
----------
Müller, M. (2007). Dynamic Time Warping. In *Information Retrieval for Music and Motion*, Springer.
Taha, A. A., & Hanbury, A. (2015). An efficient algorithm for calculating the exact Hausdorff distance. *IEEE
Transactions on Pattern Analysis and Machine Intelligence* 37(11) (the early break of the directed distance).
"""

from __future__ import annotations

import math

import numpy as np

from lfd.metrics._kernel import _directed_hausdorff_squared, _dtw_score, _pair

__all__ = ["dtw_score", "hausdorff"]


def hausdorff(a: np.ndarray, b: np.ndarray) -> float:
    """Symmetric Hausdorff distance between two point sets.

    Parameters
    ----------
    a : array, shape (n_a, n_dims)
    b : array, shape (n_b, n_dims)

    Returns
    -------
    float
        ``max(sup_a inf_b |a - b|, sup_b inf_a |a - b|)``, in the unit of the points: the same number as
        ``max(scipy.spatial.distance.directed_hausdorff(a, b)[0], directed_hausdorff(b, a)[0])`` (tested), each
        squared distance summed over the dimensions in order, the square root taken once.
    """
    a, b = _pair(a, b, "hausdorff")
    a, b = np.ascontiguousarray(a), np.ascontiguousarray(b)
    return math.sqrt(max(_directed_hausdorff_squared(a, b), _directed_hausdorff_squared(b, a)))


def dtw_score(a: np.ndarray, b: np.ndarray, root: bool = False) -> float:
    """DTW score: the sum of squared Euclidean costs along the optimal warping path, or its square root.

    Parameters
    ----------
    a : array, shape (n_a, n_dims)
    b : array, shape (n_b, n_dims)
    root : bool
        False: the squared form, the metrics note's eq. 12 (no final root). True: its square root, the form
        ``tslearn.metrics.dtw`` returns and the one the paper's T3 magnitudes fit (SPEC section 5).

    Returns
    -------
    float
        ``tslearn.metrics.dtw(a, b) ** 2``, or ``tslearn.metrics.dtw(a, b)`` with ``root`` (both tested equal), in
        the points' unit squared (or the points' unit): the same recursion, compiled once and cached on disk (a
        fresh process saves tslearn's ~8 s of compilation) and in O(n_b) memory (tslearn fills the whole
        (n_a, n_b) matrix: 0.8 GB for two 10k-sample recordings).
    """
    a, b = _pair(a, b, "dtw_score")
    squared = float(_dtw_score(a, b, None, None, 0.0))
    return float(np.sqrt(squared)) if root else squared
