"""1-D max pooling on the CPU, compiled: the forward and backward passes of ``torch.nn.functional.max_pool1d``
(no padding, no dilation, floor mode) as torch's CPU kernels compute them, in one loop each.

Torch runs a pooling whose input needs a gradient through its 2-D kernel with indices, which costs more than the
convolution before it on the localization net's small tensors. Here the forward pass keeps, per window, the first
maximum (a NaN wins and stays, as in torch), and the backward pass adds each output's gradient to its input in the
outputs' order onto zeros, the same additions in the same dtype: the same values and gradients, bit for bit.
"""

from __future__ import annotations

import math

import numba
import numpy as np

__all__ = ["max_pool_backward", "max_pool_forward"]


@numba.njit(cache=True, nogil=True)
def max_pool_forward(signals, kernel, stride):  # pragma: no cover - compiled
    """``signals`` (n_signals, n_channels, n_samples) -> the maxima (n_signals, n_channels, n_windows) and the
    sample index of each (int64), windows of ``kernel`` samples every ``stride``."""
    n_signals, n_channels, n_samples = signals.shape
    n_windows = (n_samples - kernel) // stride + 1
    maxima = np.empty((n_signals, n_channels, n_windows), dtype=signals.dtype)
    indices = np.empty((n_signals, n_channels, n_windows), dtype=np.int64)
    for i in range(n_signals):
        for j in range(n_channels):
            row, best, where = signals[i, j], maxima[i, j], indices[i, j]
            # torch starts each window at -inf and takes a sample that is greater or NaN: its first sample always
            # (kept at -inf when it is -inf); the offsets run outermost so that the loop over windows vectorizes
            for k in range(n_windows):
                best[k], where[k] = row[k * stride], k * stride
            for m in range(1, kernel):
                for k in range(n_windows):
                    value = row[k * stride + m]
                    if value > best[k] or math.isnan(value):
                        best[k], where[k] = value, k * stride + m
    return maxima, indices


@numba.njit(cache=True, nogil=True)
def max_pool_backward(grad, indices, n_samples):  # pragma: no cover - compiled
    """The input's gradient (n_signals, n_channels, n_samples) from the outputs' ``grad`` and their ``indices``."""
    n_signals, n_channels, n_windows = grad.shape
    grad_signals = np.zeros((n_signals, n_channels, n_samples), dtype=grad.dtype)
    for i in range(n_signals):
        for j in range(n_channels):
            for k in range(n_windows):
                grad_signals[i, j, indices[i, j, k]] += grad[i, j, k]
    return grad_signals
