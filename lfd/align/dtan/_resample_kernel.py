"""Linear interpolation of signals at warped positions on the CPU, compiled: :func:`lfd.align.dtan.cpab.resample`
and its gradient to the positions, by the same operations in the same dtype as torch's tensor code.

The forward pass rounds each step to the dtype of the signals as torch's operations do (``clamp``, ``* (n - 1)``,
``floor``, ``-``, ``gather``, ``high - low``, ``weight * ...``, ``low + ...``; a product of two float32 values, or of a
float32 value and a small integer, is exact in float64, so rounding it once to float32 is float32 arithmetic). The
backward pass computes the per-channel products ``grad * (high - low)``, which torch's autograd then sums over the
channels (:mod:`lfd.align.dtan.cpab` keeps that sum a tensor operation), and the rest of the chain rule to the
positions (``* (n - 1)``, zero outside [0, 1]).
"""

from __future__ import annotations

import math

import numba
import numpy as np

__all__ = ["resample_backward_positions", "resample_backward_products", "resample_forward"]


@numba.njit(cache=True, nogil=True)
def resample_forward(signals, positions):  # pragma: no cover - compiled
    """``signals`` (n_warps, n_channels, n_samples) read at ``positions`` (n_warps, n_points), both of one dtype:
    the resampled signals (n_warps, n_channels, n_points) and ``high - low`` (the same shape) for the gradient."""
    n_warps, n_channels, n_samples = signals.shape
    n_points = positions.shape[1]
    out = np.empty((n_warps, n_channels, n_points), dtype=signals.dtype)
    slopes = np.empty((n_warps, n_channels, n_points), dtype=signals.dtype)
    scaled = np.empty(n_points, dtype=positions.dtype)
    weight = np.empty(n_points, dtype=positions.dtype)
    below = np.empty(n_points, dtype=np.int64)
    for w in range(n_warps):
        for p in range(n_points):
            scaled[p] = min(max(positions[w, p], 0.0), 1.0) * (n_samples - 1)  # rounded to the dtype here
            below[p] = min(max(math.floor(scaled[p]), 0), n_samples - 2)
            weight[p] = scaled[p] - below[p]
        for c in range(n_channels):
            for p in range(n_points):
                low = signals[w, c, below[p]]
                slopes[w, c, p] = signals[w, c, below[p] + 1] - low
                out[w, c, p] = low + weight[p] * slopes[w, c, p]
    return out, slopes


@numba.njit(cache=True, nogil=True)
def resample_backward_products(grad, slopes):  # pragma: no cover - compiled
    """``grad * slopes``, elementwise, in their dtype."""
    products = np.empty(grad.shape, dtype=grad.dtype)
    for w in range(grad.shape[0]):
        for c in range(grad.shape[1]):
            for p in range(grad.shape[2]):
                products[w, c, p] = grad[w, c, p] * slopes[w, c, p]
    return products


@numba.njit(cache=True, nogil=True)
def resample_backward_positions(weight_grad, positions, n_samples):  # pragma: no cover - compiled
    """The positions' gradient (n_warps, n_points) from the interpolation weights' (n_warps, n_points), as torch's
    chain rule computes it: ``* (n_samples - 1)``, and 0 where the position was clamped."""
    grad = np.empty(positions.shape, dtype=weight_grad.dtype)
    for w in range(positions.shape[0]):
        for p in range(positions.shape[1]):
            inside = positions[w, p] >= 0.0 and positions[w, p] <= 1.0
            grad[w, p] = weight_grad[w, p] * (n_samples - 1) if inside else 0.0
    return grad
