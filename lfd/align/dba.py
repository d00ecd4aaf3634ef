"""DBA: DTW Barycenter Averaging, through tslearn's majorize-minimize iteration.

The loop is ``tslearn.barycenters.dtw_barycenter_averaging`` (one initialisation) step for step, written out with
tslearn's own assignment and update functions so that the iteration count, the cost history and the final DTW paths
come back too; its result equals tslearn's to machine precision (tested).

References
----------
Petitjean, F., Ketterlin, A., & Gançarski, P. (2011). A global averaging method for dynamic time warping, with
applications to clustering. *Pattern Recognition* 44(3), 678-693.
"""

from __future__ import annotations

import numpy as np
from tslearn.barycenters.dba import _init_avg, _mm_assignment, _mm_update_barycenter, _mm_valence_warping

from lfd.align._grid import common_grid, warp_onto
from lfd.align.base import Aligner, Alignment
from lfd.demos import DemoSet

__all__ = ["DBA"]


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
        self.n_points = n_points
        self.max_iter = max_iter
        self.tol = tol

    def _fit(self, demos: DemoSet) -> Alignment:
        series = common_grid(demos, self.n_points)
        weights = np.ones(len(series))
        size = series.shape[1]
        barycenter = _init_avg(series, size)
        history: list[float] = []
        paths: list = []
        converged = False
        for _ in range(self.max_iter):
            paths, cost = _mm_assignment(series, barycenter, weights)
            valence, warping = _mm_valence_warping(paths, size, weights)
            barycenter = _mm_update_barycenter(series, valence, warping)
            previous = history[-1] if history else np.inf
            history.append(float(cost))
            if abs(previous - cost) < self.tol or previous < cost:  # tslearn stops on both (MM cannot go up)
                converged = True
                break
        paths = [np.asarray(path, dtype=np.intp) for path in paths]
        aligned = np.stack([warp_onto(path, x, size) for path, x in zip(paths, series, strict=True)])
        learned = {"paths": paths, "cost": np.asarray(history), "n_iter": len(history)}
        return Alignment(barycenter=barycenter, aligned=aligned, method=self.name, learned=learned, converged=converged)
