"""Geometric distances between two sampled curves: Hausdorff distance and DTW score (SPEC §5).

References
----------
Müller, M. (2007). Dynamic Time Warping. In *Information Retrieval for Music and Motion*, Springer.
"""

from __future__ import annotations

import numpy as np
from scipy.spatial.distance import directed_hausdorff

__all__ = ["dtw_score", "hausdorff"]


def _points(values: np.ndarray, what: str) -> np.ndarray:
    values = np.asarray(values, dtype=np.float64)
    if values.ndim == 1:
        values = values[:, None]
    if values.ndim != 2 or values.shape[0] == 0:
        raise ValueError(f"{what}: expected an array of shape (n_points, n_dims), got {values.shape}")
    if not np.isfinite(values).all():
        raise ValueError(f"{what}: has NaN or infinite values")
    return values


def hausdorff(a: np.ndarray, b: np.ndarray) -> float:
    """Symmetric Hausdorff distance between two point sets.

    Parameters
    ----------
    a : array, shape (n_a, n_dims)
    b : array, shape (n_b, n_dims)

    Returns
    -------
    float
        ``max(sup_a inf_b |a - b|, sup_b inf_a |a - b|)``, in the unit of the points.
    """
    a, b = _points(a, "hausdorff: a"), _points(b, "hausdorff: b")
    if a.shape[1] != b.shape[1]:
        raise ValueError(f"hausdorff: a has {a.shape[1]} dimensions, b has {b.shape[1]}")
    return float(max(directed_hausdorff(a, b)[0], directed_hausdorff(b, a)[0]))


def dtw_score(a: np.ndarray, b: np.ndarray) -> float:
    """DTW score: the sum of squared Euclidean costs along the optimal warping path (no final root).

    Parameters
    ----------
    a : array, shape (n_a, n_dims)
    b : array, shape (n_b, n_dims)

    Returns
    -------
    float
        ``tslearn.metrics.dtw(a, b) ** 2``.
    """
    from tslearn.metrics import dtw

    a, b = _points(a, "dtw_score: a"), _points(b, "dtw_score: b")
    if a.shape[1] != b.shape[1]:
        raise ValueError(f"dtw_score: a has {a.shape[1]} dimensions, b has {b.shape[1]}")
    return float(dtw(a, b, be="numpy") ** 2)  # be: else tslearn prints both arrays to pick a backend
