"""A 1-D max pooling followed by a ReLU on the CPU, compiled: ``relu(max_pool1d(x, kernel, stride))`` (no padding,
no dilation, floor mode) and its gradient as torch's CPU kernels compute them, in one loop each.

Torch runs a pooling whose input needs a gradient through its 2-D kernel with indices, which costs more than the
convolution before it on the localization net's small tensors, and the ReLU is one more operation each way. Here
the forward pass keeps, per window, the first maximum (a NaN wins and stays, as in torch) and clamps it at 0 as
torch's ``clamp_min`` does (``0 if v < 0 else v``); the backward pass drops the gradient where the output is
``<= 0`` (torch's ``threshold_backward``) and adds each output's gradient to its input in the outputs' order onto
zeros, the same additions in the same dtype: the same values and gradients, bit for bit.
"""

from __future__ import annotations

import math

import numba
import numpy as np

__all__ = ["pool_relu_backward", "pool_relu_forward"]


@numba.njit(cache=True, nogil=True)
def pool_relu_forward(signals, kernel, stride):  # pragma: no cover - compiled
    """``signals`` (n_signals, n_channels, n_samples) -> the ReLU of the window maxima (n_signals, n_channels,
    n_windows) and the sample index of each maximum (int64), windows of ``kernel`` samples every ``stride``."""
    n_signals, n_channels, n_samples = signals.shape
    n_windows = (n_samples - kernel) // stride + 1
    out = np.empty((n_signals, n_channels, n_windows), dtype=signals.dtype)
    indices = np.empty((n_signals, n_channels, n_windows), dtype=np.int64)
    for i in range(n_signals):
        for j in range(n_channels):
            row, best, where = signals[i, j], out[i, j], indices[i, j]
            # torch starts each window at -inf and takes a sample that is greater or NaN: its first sample always
            # (kept at -inf when it is -inf). The window's maximum and its index stay in registers, and each sample
            # is taken by a select, not a branch (random signs mispredict half the branches)
            for k in range(n_windows):
                start = k * stride
                top, at = row[start], start
                for m in range(1, kernel):
                    value = row[start + m]
                    take = (value > top) | (value != value)
                    top = value if take else top
                    at = start + m if take else at
                best[k] = 0.0 if top < 0.0 else top
                where[k] = at
    return out, indices


@numba.njit(cache=True, nogil=True)
def pool_relu_backward(grad, out, indices, n_samples):  # pragma: no cover - compiled
    """The input's gradient (n_signals, n_channels, n_samples) from the outputs' ``grad``, the outputs ``out`` and
    the indices of their maxima."""
    n_signals, n_channels, n_windows = grad.shape
    grad_signals = np.zeros((n_signals, n_channels, n_samples), dtype=grad.dtype)
    for i in range(n_signals):
        for j in range(n_channels):
            for k in range(n_windows):
                if out[i, j, k] > 0.0 or math.isnan(out[i, j, k]):
                    grad_signals[i, j, indices[i, j, k]] += grad[i, j, k]
    return grad_signals
