"""DTW-GI: dynamic time warping under a global rigid map, pairwise and as a barycenter.

Pairwise (:func:`dtw_gi`): find the path and the rigid map ``y -> y R^T + b`` that minimise the DTW cost between
``x`` and the mapped ``y`` by alternating a DTW path (:func:`lfd.metrics.dtw.dtw_path`, tslearn's path) and an
orthogonal Procrustes step on the matched pairs (``M = (x - mean x)^T W (y - mean y) = U S V^T``, ``R = U V^T``, with
the last singular direction flipped when only rotations are allowed), until the path stops changing. Barycenter
(:class:`DTWGI`): DBA where each demo is first mapped by its own rigid transform to the current barycenter, started
from the Euclidean mean of the demos as in the reference implementation (rtavenar/dtw_gi), optionally from several
starts.

References
----------
Vayer, T., Chapel, L., Courty, N., Flamary, R., Soullard, Y., & Tavenard, R. (2020). Time series alignment with
global invariances. *arXiv:2002.03848*.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from lfd._arguments import count
from lfd.align._grid import common_grid, warp_onto
from lfd.align.base import Aligner, Alignment
from lfd.demos import DemoSet
from lfd.metrics.dtw import dtw_path

__all__ = ["DTWGI", "RigidMatch", "dtw_gi", "procrustes"]


@dataclass(frozen=True, eq=False)
class RigidMatch:
    """The result of :func:`dtw_gi`.

    Attributes
    ----------
    path : array of int, shape (n_pairs, 2)
        DTW path as (index in x, index in y) pairs.
    rotation : array, shape (n_dims, n_dims)
        ``R`` of the map ``y -> y R^T + offset``; orthogonal, det +1 unless reflections were allowed.
    offset : array, shape (n_dims,)
    cost : float
        Sum of squared distances along the path between x and the mapped y (the DTW score).
    n_rounds : int
        DTW / Procrustes rounds used.
    converged : bool
        True when the path stopped changing within the round limit.
    """

    path: np.ndarray
    rotation: np.ndarray
    offset: np.ndarray
    cost: float
    n_rounds: int
    converged: bool

    def apply(self, y: np.ndarray) -> np.ndarray:
        """Map points ``y`` (n, n_dims) by this transform."""
        return y @ self.rotation.T + self.offset


def procrustes(x: np.ndarray, y: np.ndarray, reflections: bool = False) -> tuple[np.ndarray, np.ndarray]:
    """Rigid map that best sends matched points ``y`` onto ``x`` in least squares.

    Parameters
    ----------
    x, y : array, shape (n_pairs, n_dims)
        Matched points (row i of y goes to row i of x).
    reflections : bool
        Allow improper maps (det -1).

    Returns
    -------
    rotation : array, shape (n_dims, n_dims)
    offset : array, shape (n_dims,)
        ``x ~ y @ rotation.T + offset``.
    """
    x_mean, y_mean = x.mean(axis=0), y.mean(axis=0)
    u, _, vt = np.linalg.svd((x - x_mean).T @ (y - y_mean))
    if not reflections and np.linalg.det(u @ vt) < 0:
        u[:, -1] = -u[:, -1]
    rotation = u @ vt
    return rotation, x_mean - rotation @ y_mean


def _arc_length_pairs(x: np.ndarray, y: np.ndarray) -> np.ndarray:
    """Index pairs at equal normalized arc length, a start for the alternation.

    Arc length is invariant to rigid maps and to pauses, so on clean data these pairs are nearly the right ones.
    """

    def normalized(series: np.ndarray) -> np.ndarray:
        length = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(series, axis=0), axis=1))])
        return length / length[-1] if length[-1] > 0 else np.linspace(0.0, 1.0, len(series))

    s_x, s_y = normalized(x), normalized(y)
    nearest = np.clip(np.searchsorted(s_y, s_x), 1, len(y) - 1)
    nearest -= (s_x - s_y[nearest - 1]) < (s_y[nearest] - s_x)
    return np.stack([np.arange(len(x)), nearest], axis=1)


def dtw_gi(
    x: np.ndarray,
    y: np.ndarray,
    rotation: np.ndarray | None = None,
    offset: np.ndarray | None = None,
    max_rounds: int = 20,
    reflections: bool = False,
) -> RigidMatch:
    """DTW between ``x`` and ``y`` under a global rigid map of ``y``.

    Parameters
    ----------
    x : array, shape (n_x, n_dims)
        The reference series.
    y : array, shape (n_y, n_dims)
        The series that is mapped.
    rotation, offset : array, shape (n_dims, n_dims) and (n_dims,), optional
        Starting map; without it, the Procrustes map on samples at equal normalized arc length.
    max_rounds : int
        Limit on DTW / Procrustes rounds (20 in the DTW-GI paper's setting).
    reflections : bool
        Allow improper orthogonal maps; rotations only by default.

    Returns
    -------
    RigidMatch
    """
    x, y = np.asarray(x, dtype=np.float64), np.asarray(y, dtype=np.float64)
    if rotation is None or offset is None:
        pairs = _arc_length_pairs(x, y)
        rotation, offset = procrustes(x[pairs[:, 0]], y[pairs[:, 1]], reflections)
    previous = None
    converged = False
    for n_rounds in range(1, max_rounds + 1):
        path, _ = dtw_path(x, y @ rotation.T + offset)
        if previous is not None and np.array_equal(path, previous):
            converged = True
            break
        rotation, offset = procrustes(x[path[:, 0]], y[path[:, 1]], reflections)
        previous = path
    cost = float(np.sum((x[path[:, 0]] - (y[path[:, 1]] @ rotation.T + offset)) ** 2))
    return RigidMatch(path, rotation, offset, cost, n_rounds, converged)


class DTWGI(Aligner):
    """DTW-GI barycenter: DBA on demos that each carry their own rigid map onto the barycenter.

    The demos are resampled to a common grid; the barycenter starts as their Euclidean mean (the sample-by-sample
    mean, as the reference implementation's ``_init_avg``). Each iteration matches every demo to the barycenter with
    :func:`dtw_gi` (warm-started from its last map) and replaces each barycenter sample by the mean of the mapped
    samples matched to it. With ``n_init > 1`` further starts are tried, demo 0, demo 1, ... in turn, and the run
    with the lowest final mean DTW cost is kept.

    Parameters
    ----------
    n_points : int, optional
        Length of the common grid and of the barycenter; None keeps the longest demo's length.
    max_iter : int
        Barycenter iteration limit (per start).
    tol : float
        Stop when the mean DTW cost changes by less than this.
    max_rounds : int
        Round limit of each pairwise match.
    reflections : bool
        Allow improper maps (det -1).
    n_init : int
        Number of starts, at least 1 and at most ``n_demos + 1``: the Euclidean mean, then demo 0, demo 1, ...

    Notes
    -----
    ``learned`` holds ``rotations`` (n_demos, n_dims, n_dims) and ``offsets`` (n_demos, n_dims), with demo i mapped
    as ``x_i @ rotations[i].T + offsets[i]``; ``paths`` ((n_pairs, 2) pairs (barycenter index, demo index)),
    ``cost`` per iteration and ``n_iter`` of the kept start; ``start`` (its name, ``"euclidean_mean"`` or
    ``"demo <i>"``), ``initial`` (n_points, n_dims), the barycenter it started from, and ``start_costs``, each
    start's final mean cost. ``aligned`` is each mapped demo carried onto the barycenter's index.
    """

    name = "dtwgi"
    min_demos = 2

    def __init__(
        self,
        n_points: int | None = None,
        max_iter: int = 30,
        tol: float = 1e-5,
        max_rounds: int = 20,
        reflections: bool = False,
        n_init: int = 1,
    ) -> None:
        self.n_points = None if n_points is None else count("n_points", n_points, 2)
        self.max_iter = count("max_iter", max_iter, 1)
        self.tol = tol
        self.max_rounds = max_rounds
        self.reflections = reflections
        self.n_init = n_init

    def _fit(self, demos: DemoSet) -> Alignment:
        if isinstance(self.n_init, bool) or int(self.n_init) != self.n_init or not 1 <= self.n_init <= len(demos) + 1:
            raise ValueError(
                f"{self.name}: n_init must be an integer from 1 to n_demos + 1 = {len(demos) + 1} (the Euclidean mean, "
                f"then each demo), got {self.n_init!r}"
            )
        series = common_grid(demos, self.n_points)
        starts = [("euclidean_mean", series.mean(axis=0))]
        starts += [(f"demo {index}", series[index].copy()) for index in range(int(self.n_init) - 1)]
        runs = [(name, initial, *self._descend(series, initial)) for name, initial in starts]
        start_costs = np.array([run[-1][-1] for run in runs])
        name, initial, barycenter, matches, converged, history = runs[int(np.argmin(start_costs))]
        size = series.shape[1]
        aligned = np.stack([warp_onto(m.path, m.apply(x), size) for m, x in zip(matches, series, strict=True)])
        learned = {
            "rotations": np.stack([m.rotation for m in matches]),
            "offsets": np.stack([m.offset for m in matches]),
            "paths": [m.path for m in matches],
            "cost": np.asarray(history),
            "n_iter": len(history),
            "start": name,
            "initial": initial,
            "start_costs": start_costs,
        }
        return Alignment(barycenter=barycenter, aligned=aligned, method=self.name, learned=learned, converged=converged)

    def _descend(
        self, series: np.ndarray, barycenter: np.ndarray
    ) -> tuple[np.ndarray, list[RigidMatch], bool, list[float]]:
        """DBA under rigid maps from one start: the barycenter, the last matches, convergence, the cost history."""
        n_demos, size, n_dims = series.shape
        maps: list[tuple[np.ndarray | None, np.ndarray | None]] = [(None, None)] * n_demos
        history: list[float] = []
        matches: list[RigidMatch] = []
        converged = False
        for _ in range(self.max_iter):
            matches = [
                dtw_gi(barycenter, x, rotation, offset, self.max_rounds, self.reflections)
                for x, (rotation, offset) in zip(series, maps, strict=True)
            ]
            maps = [(match.rotation, match.offset) for match in matches]
            cost = float(np.mean([match.cost for match in matches]))
            sums, counts = np.zeros((size, n_dims)), np.zeros(size)
            for match, x in zip(matches, series, strict=True):
                mapped = match.apply(x)[match.path[:, 1]]
                for dim in range(n_dims):
                    sums[:, dim] += np.bincount(match.path[:, 0], weights=mapped[:, dim], minlength=size)
                counts += np.bincount(match.path[:, 0], minlength=size)
            barycenter = sums / counts[:, None]
            previous = history[-1] if history else np.inf
            history.append(cost)
            if abs(previous - cost) < self.tol or previous < cost:
                converged = True
                break
        converged = converged and all(match.converged for match in matches)
        return barycenter, matches, converged, history
