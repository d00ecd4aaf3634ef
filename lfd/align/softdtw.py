"""Soft-DTW barycenter: tslearn's objective and L-BFGS-B, in kernels compiled once and cached.

The optimisation is ``tslearn.barycenters.softdtw_barycenter`` written out (the same objective and gradient, the
same ``scipy.optimize.minimize`` call) so that the optimiser's convergence comes back; its result equals tslearn's to
machine precision (tested). The objective and its gradient are tslearn's recursions (Cuturi & Blondel's soft minimum
forward, the expected alignment backward, the Jacobian product of the squared Euclidean cost), each operation in
tslearn's order, compiled here with ``cache=True``: tslearn's own numba functions compile again in every process.

References
----------
Cuturi, M., & Blondel, M. (2017). Soft-DTW: a differentiable loss function for time-series. *ICML 2017*, 894-903.
"""

from __future__ import annotations

import math

import numba
import numpy as np
from scipy.optimize import minimize

from lfd._arguments import count
from lfd.align._grid import common_grid, warp_onto
from lfd.align.base import Aligner, Alignment
from lfd.demos import DemoSet
from lfd.metrics.dtw import dtw_path

__all__ = ["SoftDTW", "objective"]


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
        self.n_points = None if n_points is None else count("n_points", n_points, 2)
        self.max_iter = count("max_iter", max_iter, 1)
        self.tol = tol

    def _fit(self, demos: DemoSet) -> Alignment:
        if not self.gamma > 0:
            raise ValueError(f"{self.name}: gamma must be > 0, got {self.gamma!r}")
        series = common_grid(demos, self.n_points)
        start = series.mean(axis=0)
        result = minimize(
            lambda flat: objective(flat, series, self.gamma),
            start.ravel(),
            method="L-BFGS-B",
            tol=self.tol,
            jac=True,
            options={"maxiter": self.max_iter},
        )
        barycenter = result.x.reshape(start.shape)
        paths = [dtw_path(barycenter, x)[0] for x in series]
        aligned = np.stack([warp_onto(path, x, len(barycenter)) for path, x in zip(paths, series, strict=True)])
        learned = {"objective": float(result.fun), "n_iter": int(result.nit), "paths": paths}
        return Alignment(
            barycenter=barycenter, aligned=aligned, method=self.name, learned=learned, converged=bool(result.success)
        )


def objective(flat: np.ndarray, series, gamma: float) -> tuple[float, np.ndarray]:
    """Sum of the soft-DTW values of a barycenter against each series, and its gradient.

    Parameters
    ----------
    flat : array, shape (n_points * n_dims,)
        The barycenter, raveled (the optimiser's vector).
    series : sequence of arrays, each (n_i, n_dims)
        The series, of any lengths.
    gamma : float
        Smoothing, > 0.

    Returns
    -------
    value : float
        ``sum_i softDTW_gamma(barycenter, series_i)`` under the squared Euclidean cost.
    gradient : array, shape (n_points * n_dims,)
        Its derivative with respect to ``flat``: ``tslearn.barycenters.softdtw._acc_softdtw_func(flat, series,
        ones, gamma)``, term for term (tested).
    """
    barycenter = flat.reshape(-1, series[0].shape[-1])
    total, gradient = 0.0, np.zeros_like(barycenter)
    for x in series:
        value, term = _value_and_gradient(barycenter, np.ascontiguousarray(x, dtype=np.float64), float(gamma))
        total += value
        gradient += term
    return total, gradient.ravel()


@numba.njit(cache=True, nogil=True)
def _softmin3(a, b, c, gamma):  # pragma: no cover - compiled
    """``-gamma log(exp(-a / gamma) + exp(-b / gamma) + exp(-c / gamma))``, shifted by the largest exponent."""
    a /= -gamma
    b /= -gamma
    c /= -gamma
    top = max(max(a, b), c)
    total = np.exp(a - top)
    total += np.exp(b - top)
    total += np.exp(c - top)
    return -gamma * (np.log(total) + top)


@numba.njit(cache=True, nogil=True)
def _value_and_gradient(z, x, gamma):  # pragma: no cover - compiled
    """Soft-DTW of ``z`` (m, d) against ``x`` (n, d) and its gradient with respect to z, (m, d).

    ``cost[i, j]`` is ``sqrt(sum_k (z_ik - x_jk)^2) ** 2``, scipy's ``cdist(z, x) ** 2`` as tslearn computes it (the
    root and square are kept so the bits match). Forward: ``acc[i, j] = cost[i, j] + softmin(acc[i - 1, j], acc[i, j
    - 1], acc[i - 1, j - 1])``. Backward: ``e[i, j]``, the expected alignment, from its three successors weighted by
    ``exp((acc[next] - acc[i, j] - cost[next]) / gamma)``. The gradient is ``sum_j e[i, j] 2 (z_i - x_j)``
    (:func:`_jacobian_product`)."""
    m, n, n_dims = z.shape[0], x.shape[0], z.shape[1]
    cost = np.empty((m, n))
    for i in range(m):
        for j in range(n):
            squared = 0.0
            for k in range(n_dims):
                diff = z[i, k] - x[j, k]
                squared += diff * diff
            root = math.sqrt(squared)
            cost[i, j] = root * root
    acc = np.empty((m, n))
    for i in range(m):
        for j in range(n):
            acc[i, j] = cost[i, j]
            if i + j != 0:
                acc[i, j] += _softmin3(
                    acc[i - 1, j] if i != 0 else np.inf,
                    acc[i, j - 1] if j != 0 else np.inf,
                    acc[i - 1, j - 1] if i * j != 0 else np.inf,
                    gamma,
                )
    e = np.empty((m, n))
    e[m - 1, n - 1] = 1.0
    for j in range(n, 0, -1):  # tslearn's indices: cell (i - 1, j - 1), successors at i and j where they exist
        for i in range(m, 0, -1):
            if j == n and i == m:
                continue
            here = acc[i - 1, j - 1]
            below = np.exp((acc[i, j - 1] - here - cost[i, j - 1]) / gamma) if i != m else 0.0
            right = np.exp((acc[i - 1, j] - here - cost[i - 1, j]) / gamma) if j != n else 0.0
            diag = np.exp((acc[i, j] - here - cost[i, j]) / gamma) if i != m and j != n else 0.0
            below = 0.0 if np.isnan(below) else below  # inf - inf where costs overflowed: no weight (tslearn's rule)
            right = 0.0 if np.isnan(right) else right
            diag = 0.0 if np.isnan(diag) else diag
            e_below = e[i, j - 1] if i != m else 0.0
            e_right = e[i - 1, j] if j != n else 0.0
            e_diag = e[i, j] if i != m and j != n else 0.0
            e[i - 1, j - 1] = e_below * below + e_right * right + e_diag * diag
    return acc[m - 1, n - 1], _jacobian_product(z, x, e)


@numba.njit(cache=True, nogil=True, fastmath=True)
def _jacobian_product(z, x, e):  # pragma: no cover - compiled
    """``g[i, k] = sum_j e[i, j] 2 (z_ik - x_jk)``, (m, d); fastmath as in tslearn, whose bits it reproduces."""
    m, n, n_dims = z.shape[0], x.shape[0], z.shape[1]
    g = np.zeros((m, n_dims))
    for i in range(m):
        for j in range(n):
            for k in range(n_dims):
                g[i, k] += e[i, j] * 2 * (z[i, k] - x[j, k])
    return g
