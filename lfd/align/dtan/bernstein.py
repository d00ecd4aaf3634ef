"""The SS/DTAN input preparation of Braglia et al.: each curve as a least-squares Bernstein polynomial, resampled.

Their script fitted every spatially sampled curve with 15 Bernstein basis functions (a degree-14 Bezier curve) over
its normalized parameter ``u in [0, 1]`` by least squares, and evaluated the fit at 150 uniform ``u``. The fit
smooths the curve and gives every demonstration the same length.
"""

from __future__ import annotations

import numpy as np
from scipy.special import comb

__all__ = ["bernstein_basis", "bernstein_resample"]


def bernstein_basis(u: np.ndarray, n_functions: int = 15) -> np.ndarray:
    """Bernstein basis of degree ``n_functions - 1`` at parameters ``u``.

    Parameters
    ----------
    u : array, shape (n_samples,)
        Parameters in [0, 1].
    n_functions : int
        Number of basis functions (degree + 1), at least 1.

    Returns
    -------
    array, shape (n_samples, n_functions)
        ``B[i, k] = C(n, k) u_i^k (1 - u_i)^(n - k)`` with ``n = n_functions - 1``.
    """
    degree = n_functions - 1
    k = np.arange(n_functions)
    u = np.asarray(u, dtype=np.float64)[:, None]
    return comb(degree, k) * u**k * (1.0 - u) ** (degree - k)


def bernstein_resample(u: np.ndarray, x: np.ndarray, n_points: int = 150, n_functions: int = 15) -> np.ndarray:
    """Least-squares Bernstein fit of one curve, evaluated at ``n_points`` uniform parameters.

    Parameters
    ----------
    u : array, shape (n_samples,)
        The curve's normalized parameter, non-decreasing from 0 to 1 (arc length or time).
    x : array, shape (n_samples, n_dims)
        The curve's samples; at least ``n_functions`` of them.
    n_points : int
        Samples of the output, on ``linspace(0, 1, n_points)``.
    n_functions : int
        Basis functions of the fit.

    Returns
    -------
    array, shape (n_points, n_dims)
    """
    x = np.asarray(x, dtype=np.float64)
    if x.shape[0] < n_functions:
        raise ValueError(f"bernstein: {x.shape[0]} samples cannot fix {n_functions} basis functions")
    coefficients, *_ = np.linalg.lstsq(bernstein_basis(u, n_functions), x, rcond=None)
    return bernstein_basis(np.linspace(0.0, 1.0, n_points), n_functions) @ coefficients
