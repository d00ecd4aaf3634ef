"""Soft-DTW barycenter, through tslearn's objective and L-BFGS-B.

The optimisation is ``tslearn.barycenters.softdtw_barycenter`` written out (tslearn's objective and gradient, the
same ``scipy.optimize.minimize`` call) so that the optimiser's convergence comes back; its result equals tslearn's to
machine precision (tested).

References
----------
Cuturi, M., & Blondel, M. (2017). Soft-DTW: a differentiable loss function for time-series. *ICML 2017*, 894-903.
"""

from __future__ import annotations

import numpy as np
from scipy.optimize import minimize
from tslearn.barycenters.softdtw import _acc_softdtw_func
from tslearn.metrics import dtw_path

from lfd.align._grid import common_grid, warp_onto
from lfd.align.base import Aligner, Alignment
from lfd.demos import DemoSet

__all__ = ["SoftDTW"]


class SoftDTW(Aligner):
    """Soft-DTW barycenter of demos resampled to a common grid, started from their Euclidean mean.

    Parameters
    ----------
    gamma : float
        Smoothing of the soft minimum, in squared data units; smaller is closer to DTW. The paper does not give it;
        1.0 is tslearn's default.
    n_points : int, optional
        Length of the common grid and of the barycenter; None keeps the longest demo's length.
    max_iter : int
        L-BFGS-B iteration limit (tslearn's default 50).
    tol : float
        L-BFGS-B tolerance (tslearn's default 1e-3).

    Notes
    -----
    ``learned`` holds ``objective`` (the soft-DTW sum at the barycenter), ``n_iter`` and ``paths``: the hard DTW
    path of each demo onto the barycenter, (n_pairs, 2) pairs (barycenter index, demo index), which carry the demos
    onto the barycenter's index for ``aligned``.
    """

    name = "softdtw"
    min_demos = 2

    def __init__(self, gamma: float = 1.0, n_points: int | None = None, max_iter: int = 50, tol: float = 1e-3) -> None:
        self.gamma = gamma
        self.n_points = n_points
        self.max_iter = max_iter
        self.tol = tol

    def _fit(self, demos: DemoSet) -> Alignment:
        if not self.gamma > 0:
            raise ValueError(f"{self.name}: gamma must be > 0, got {self.gamma!r}")
        series = common_grid(demos, self.n_points)
        weights = np.ones(len(series))
        start = series.mean(axis=0)
        result = minimize(
            lambda flat: _acc_softdtw_func(flat, list(series), weights, self.gamma),
            start.ravel(),
            method="L-BFGS-B",
            tol=self.tol,
            jac=True,
            options={"maxiter": self.max_iter},
        )
        barycenter = result.x.reshape(start.shape)
        paths = [np.asarray(dtw_path(barycenter, x, be="numpy")[0], dtype=np.intp) for x in series]
        aligned = np.stack([warp_onto(path, x, len(barycenter)) for path, x in zip(paths, series, strict=True)])
        learned = {"objective": float(result.fun), "n_iter": int(result.nit), "paths": paths}
        return Alignment(
            barycenter=barycenter, aligned=aligned, method=self.name, learned=learned, converged=bool(result.success)
        )
