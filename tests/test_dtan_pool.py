"""The localization net's compiled pooling and ReLU (lfd.align.dtan.net.pool_relu) against torch's own
(``torch.relu(torch.nn.functional.max_pool1d(...))``, the oracle): the same outputs and the same input gradients, bit
for bit, ties included (torch gives a window's gradient to its first maximum; with stride < kernel a sample is in two
windows and its gradient is the sum of both), zeros of either sign, NaN and infinite samples."""

import pytest
import torch

from lfd.align.dtan.net import pool_relu

INT = {torch.float32: torch.int32, torch.float64: torch.int64}


def _output_and_gradient(function, signals, weights):
    signals = signals.detach().clone().requires_grad_()
    out = function(signals)
    (out * weights).sum().backward()
    return out.detach(), signals.grad


def _assert_same_bits(signals, weights, kernel, stride):
    ours = _output_and_gradient(lambda x: pool_relu(x, kernel, stride), signals, weights)
    theirs = _output_and_gradient(lambda x: torch.relu(torch.nn.functional.max_pool1d(x, kernel, stride)), signals,
                                  weights)
    for got, expected in zip(ours, theirs, strict=True):
        assert got.dtype == expected.dtype and got.shape == expected.shape
        assert torch.equal(got.view(INT[got.dtype]), expected.view(INT[got.dtype]))


@pytest.mark.parametrize(("kernel", "stride", "dtype"), [(3, 2, torch.float32), (3, 3, torch.float32),
                                                         (3, 2, torch.float64), (4, 1, torch.float32)])
def test_pool_relu_equals_torchs_with_ties_bit_for_bit(kernel, stride, dtype):
    generator = torch.Generator().manual_seed(kernel * 10 + stride)
    # few distinct values: most windows hold ties, and samples shared by two windows are often the maximum of both
    signals = torch.randint(-2, 3, (3, 4, 29), generator=generator).to(dtype) * 0.5
    signals[0, 0, :9] = 1.0  # a run of equal samples
    signals[1, 1, 3:9] = -0.0
    signals[1, 2, :] = torch.randn(29, generator=generator, dtype=dtype)  # distinct values
    weights = torch.randn(3, 4, (29 - kernel) // stride + 1, generator=generator, dtype=dtype)
    _assert_same_bits(signals, weights, kernel, stride)


def test_pool_relu_takes_nan_and_infinite_samples_as_torch_does():
    nan, inf = float("nan"), float("inf")
    signals = torch.tensor([[[nan, 1.0, nan, 2.0, -inf, -inf, -inf, inf, 3.0, nan, nan, -1.0, -2.0]]])
    _assert_same_bits(signals, torch.arange(1.0, 7.0).reshape(1, 1, 6), 3, 2)
