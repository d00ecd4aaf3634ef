"""Distances between orientation paths and pose paths: geodesic angle, angular Hausdorff, DTW under the pose distance.

Orientations are unit quaternions in scipy's ``(x, y, z, w)`` order (``scipy.spatial.transform.Rotation.as_quat``).
``q`` and ``-q`` are the same rotation; every distance here depends on ``|<q1, q2>|`` only. The geodesic angle
``theta = 2 acos(|<q1, q2>|)`` in [0, pi] and the pose distance ``d = sqrt(|p1 - p2|^2 + (lam theta)^2)``, ``lam``
in position unit per radian, are spatial sampling's (:func:`lfd.sampling.rotation_angle`,
:func:`lfd.sampling.pose_distance`), computed by the same compiled helper.

References
----------
Huynh, D. Q. (2009). Metrics for 3D rotations: comparison and analysis. *J. Math. Imaging Vis.* 35, 155-164.
Müller, M. (2007). Dynamic Time Warping. In *Information Retrieval for Music and Motion*, Springer.
"""

from __future__ import annotations

import numba
import numpy as np

from lfd.metrics._kernel import _dtw_score, _pair
from lfd.sampling._kernel import _angle

__all__ = ["angular_hausdorff", "orientation_metrics", "pose_dtw_score"]


def _quaternions(q: np.ndarray, what: str) -> np.ndarray:
    """Finite unit quaternions (n, 4), or ValueError naming ``what``."""
    q = np.asarray(q, dtype=np.float64)
    if q.ndim == 1:
        q = q[None, :]
    if q.ndim != 2 or q.shape[1] != 4 or q.shape[0] == 0:
        raise ValueError(f"{what}: expected quaternions of shape (n, 4) in (x, y, z, w) order, got {q.shape}")
    if not np.isfinite(q).all():
        raise ValueError(f"{what}: has NaN or infinite values")
    norms = np.linalg.norm(q, axis=1)
    worst = int(np.argmax(np.abs(norms - 1.0)))
    if abs(norms[worst] - 1.0) > 1e-6:
        raise ValueError(f"{what}: quaternion {worst} has norm {norms[worst]:.9g}; unit quaternions are needed")
    return np.ascontiguousarray(q)


def angular_hausdorff(q_a: np.ndarray, q_b: np.ndarray) -> float:
    """Symmetric Hausdorff distance between two sets of orientations under the geodesic angle.

    Parameters
    ----------
    q_a : array, shape (n_a, 4)
    q_b : array, shape (n_b, 4)
        Unit quaternions, (x, y, z, w).

    Returns
    -------
    float
        ``max(sup_a inf_b theta(a, b), sup_b inf_a theta(a, b))`` in rad, in [0, pi]; O(n_a n_b) time, no
        (n_a, n_b) matrix.
    """
    a, b = _quaternions(q_a, "angular_hausdorff: q_a"), _quaternions(q_b, "angular_hausdorff: q_b")
    return float(max(_nearest_angles(a, b).max(), _nearest_angles(b, a).max()))


def pose_dtw_score(
    x_a: np.ndarray | None, q_a: np.ndarray, x_b: np.ndarray | None, q_b: np.ndarray, lam: float
) -> float:
    """DTW score of two pose paths: the sum of squared pose distances along the optimal warping path (no root).

    Parameters
    ----------
    x_a : array, shape (n_a, n_dims), or None
        Positions of path a; None for orientation-only paths (then ``x_b`` is None too).
    q_a : array, shape (n_a, 4)
        Orientations of path a, unit quaternions (x, y, z, w).
    x_b, q_b : arrays, shapes (n_b, n_dims) and (n_b, 4), or None
        Path b.
    lam : float
        Length per radian (position unit / rad, >= 0) that weighs the angle against the position.

    Returns
    -------
    float
        ``min over warping paths of sum d^2``, ``d^2 = |p_a - p_b|^2 + (lam theta)^2``; with ``lam = 0`` it is
        :func:`lfd.metrics.dtw_score` of the positions, and for orientation-only paths it is in ``(lam rad)^2``.
    """
    if not (np.isfinite(lam) and lam >= 0.0):
        raise ValueError(f"pose_dtw_score: lam must be finite and >= 0, got {lam!r}")
    a, b = _quaternions(q_a, "pose_dtw_score: q_a"), _quaternions(q_b, "pose_dtw_score: q_b")
    if (x_a is None) != (x_b is None):
        raise ValueError("pose_dtw_score: give positions for both paths or for neither")
    if x_a is None:
        x_a, x_b = np.zeros((a.shape[0], 0)), np.zeros((b.shape[0], 0))
    else:
        x_a, x_b = _pair(x_a, x_b, "pose_dtw_score")
    for x, q, name in ((x_a, a, "a"), (x_b, b, "b")):
        if x.shape[0] != q.shape[0]:
            raise ValueError(f"pose_dtw_score: path {name} has {x.shape[0]} positions but {q.shape[0]} orientations")
    return float(_dtw_score(np.ascontiguousarray(x_a), np.ascontiguousarray(x_b), a, b, float(lam)))


@numba.njit(cache=True, nogil=True)
def _nearest_angles(a, b):  # pragma: no cover - compiled
    """For each rotation of ``a`` (n_a, 4), the angle to the nearest rotation of ``b`` (n_b, 4), shape (n_a,)."""
    out = np.empty(a.shape[0])
    for i in range(a.shape[0]):
        best, best_j = -1.0, 0
        for j in range(b.shape[0]):
            dot = abs(a[i, 0] * b[j, 0] + a[i, 1] * b[j, 1] + a[i, 2] * b[j, 2] + a[i, 3] * b[j, 3])
            if dot > best:
                best, best_j = dot, j
        out[i] = _angle(a, i, b, best_j)
    return out


def orientation_metrics(alignment, demos, lam: float) -> dict[str, float]:
    """The orientation metrics of a pose alignment, beside :func:`lfd.metrics.alignment_metrics`' positions.

    Parameters
    ----------
    alignment : Alignment
        An aligner's output on ``demos``, with ``barycenter_q`` (n_points, 4).
    demos : DemoSet
        The pose demonstrations as the aligner saw them (each with ``q``); their ``truth`` and ``truth_q`` are used
        when known.
    lam : float
        Length per radian (position unit / rad) of the pose distance in the DTW scores.

    Returns
    -------
    dict of float
        - ``angle_hausdorff`` (rad), ``pose_dtw``: the barycenter against each demo as given, averaged over demos
          (the paper's T3 reading, as ``hausdorff`` and ``dtw`` for positions).
        - With a known true path: ``truth_angle_hausdorff`` (rad), the angular Hausdorff distance to the true
          orientations; ``truth_angle_mean`` (rad), the mean of the nearest-orientation angles in both directions
          (barycenter to truth and truth to barycenter, averaged); ``truth_angle_worst_at``, where along the true
          path (0 start, 1 end, by index) the Hausdorff distance is attained; ``truth_pose_dtw``, the pose DTW score
          to the true pose path.
    """
    if alignment.barycenter_q is None:
        raise ValueError(f"orientation metrics: the alignment of set '{demos.name}' has no orientation (barycenter_q)")
    q = _quaternions(alignment.barycenter_q, "orientation metrics: barycenter_q")
    x = np.ascontiguousarray(alignment.barycenter, dtype=np.float64)
    out = {
        "angle_hausdorff": float(np.mean([angular_hausdorff(q, demo.q) for demo in demos])),
        "pose_dtw": float(np.mean([pose_dtw_score(x, q, demo.x, demo.q, lam) for demo in demos])),
    }
    if demos.truth_q is not None:
        truth_q = _quaternions(demos.truth_q, "orientation metrics: truth_q")
        to_truth, from_truth = _nearest_angles(q, truth_q), _nearest_angles(truth_q, q)
        worst = int(np.argmax(from_truth))
        if to_truth.max() > from_truth[worst]:  # attained from a barycenter sample: locate its nearest true one
            nearest = np.abs(np.einsum("ij,kj->ik", q[[int(np.argmax(to_truth))]], truth_q))
            worst = int(np.argmax(nearest))
        out["truth_angle_hausdorff"] = float(max(to_truth.max(), from_truth.max()))
        out["truth_angle_mean"] = float(0.5 * (to_truth.mean() + from_truth.mean()))
        out["truth_angle_worst_at"] = worst / (len(truth_q) - 1)
        out["truth_pose_dtw"] = pose_dtw_score(x, q, demos.truth, truth_q, lam)
    return out
