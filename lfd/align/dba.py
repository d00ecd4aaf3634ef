"""DBA: DTW Barycenter Averaging, tslearn's majorize-minimize iteration.

The loop is ``tslearn.barycenters.dtw_barycenter_averaging`` (one initialisation) step for step, written out so that
the iteration count, the cost history and the final DTW paths come back too: the assignment (:func:`assign`) takes
its paths from lfd's cached DTW kernel (:func:`lfd.metrics.dtw.dtw_path`, tslearn's path ties included) and the
update (:func:`update`) is tslearn's in the same order of sums; the result equals tslearn's to machine precision
(tested).

References
----------
Petitjean, F., Ketterlin, A., & Gançarski, P. (2011). A global averaging method for dynamic time warping, with
applications to clustering. *Pattern Recognition* 44(3), 678-693.
"""

from __future__ import annotations

import math

import numpy as np

from lfd._arguments import count
from lfd.align._grid import common_grid, warp_onto
from lfd.align.base import Aligner, Alignment
from lfd.demos import DemoSet
from lfd.metrics.dtw import dtw_path

__all__ = ["DBA", "assign", "update"]


class DBA(Aligner):
    """DTW barycenter averaging of demos resampled to a common grid.

    Parameters
    ----------
    n_points : int, optional
        Length of the common grid and of the barycenter; None keeps the longest demo's length.
    max_iter : int
        Iteration limit (tslearn's default 30).
    tol : float
        Stop when the DTW cost (mean squared DTW distance) changes by less than this (tslearn's default 1e-5).

    Notes
    -----
    ``learned`` holds ``paths`` (one (n_pairs, 2) int array per demo, pairs (barycenter index, demo index), from the
    last assignment), ``cost`` (the cost at each iteration) and ``n_iter``. ``aligned`` is each demo carried onto
    the barycenter's index along its path (mean of the matched samples).
    """

    name = "dba"
    min_demos = 2

    def __init__(self, n_points: int | None = None, max_iter: int = 30, tol: float = 1e-5) -> None:
        self.n_points = None if n_points is None else count("n_points", n_points, 2)
        self.max_iter = count("max_iter", max_iter, 1)
        self.tol = tol

    def _fit(self, demos: DemoSet) -> Alignment:
        series = common_grid(demos, self.n_points)
        size = series.shape[1]
        barycenter = series.mean(axis=0)  # tslearn's _init_avg at the series' own length
        history: list[float] = []
        paths: list = []
        converged = False
        for _ in range(self.max_iter):
            paths, cost = assign(series, barycenter)
            barycenter = update(series, paths, size)
            previous = history[-1] if history else np.inf
            history.append(cost)
            if abs(previous - cost) < self.tol or previous < cost:  # tslearn stops on both (MM cannot go up)
                converged = True
                break
        aligned = np.stack([warp_onto(path, x, size) for path, x in zip(paths, series, strict=True)])
        learned = {"paths": paths, "cost": np.asarray(history), "n_iter": len(history)}
        return Alignment(barycenter=barycenter, aligned=aligned, method=self.name, learned=learned, converged=converged)


def assign(series, barycenter: np.ndarray) -> tuple[list[np.ndarray], float]:
    """DBA's assignment: each series' DTW path onto the barycenter, and the mean squared DTW distance.

    Parameters
    ----------
    series : sequence of arrays, each (n_i, n_dims)
        Of any lengths.
    barycenter : array, shape (n_points, n_dims)

    Returns
    -------
    paths : list of int arrays, each (n_pairs, 2)
        ``(barycenter index, series index)`` pairs.
    cost : float
        ``mean_i dtw(barycenter, series_i) ** 2``: tslearn's ``_mm_assignment`` with unit weights, its square of
        the root distance included.
    """
    paths, cost = [], 0.0
    for x in series:
        path, squared = dtw_path(barycenter, x)
        paths.append(path)
        cost += math.sqrt(squared) ** 2
    return paths, cost / len(series)


def update(series, paths: list[np.ndarray], n_points: int) -> np.ndarray:
    """DBA's update: each barycenter sample becomes the mean of the samples matched to it over all series.

    Parameters
    ----------
    series : sequence of arrays, each (n_i, n_dims)
    paths : list of int arrays, each (n_pairs, 2)
        From :func:`assign`.
    n_points : int
        Length of the barycenter.

    Returns
    -------
    array, shape (n_points, n_dims)
        tslearn's ``_mm_update_barycenter`` after ``_mm_valence_warping`` (unit weights), bit for bit: each series'
        0/1 warping matrix (n_points, n_i) times the series, those products added series after series, times the
        reciprocal of the match counts. The product is the same BLAS call as tslearn's, so the sums come in the same
        order (a sum along the path differs in the last bits past 256 samples, and a barycenter off by one bit
        can break a tie between equal samples differently at the next assignment); it costs n_points x n_i floats
        a series, as in tslearn.
    """
    n_dims = series[0].shape[-1]
    sums, counts = np.zeros((n_points, n_dims)), np.zeros(n_points)
    matrices: dict[int, np.ndarray] = {}  # one zero matrix per series length, its path's ones cleared after use
    for path, x in zip(paths, series, strict=True):
        x = np.asarray(x, dtype=np.float64)
        if x.shape[0] not in matrices:
            matrices[x.shape[0]] = np.zeros((n_points, x.shape[0]))
        warping = matrices[x.shape[0]]
        warping[path[:, 0], path[:, 1]] = 1.0
        sums += warping.dot(x)
        warping[path[:, 0], path[:, 1]] = 0.0
        counts += np.bincount(path[:, 0], minlength=n_points)
    return (1.0 / counts)[:, None] * sums  # tslearn: diag(1 / counts) @ sums, whose other terms are exact zeros
