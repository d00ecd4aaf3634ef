"""The localization net's compiled max pooling (lfd.align.dtan.net.MaxPool) against torch's own
(torch.nn.functional.max_pool1d, the oracle): the same maxima and the same input gradients, bit for bit, ties
included (torch gives a window's gradient to its first maximum; with stride < kernel a sample is in two windows and
its gradient is the sum of both), and NaN and infinite samples."""

import pytest
import torch

from lfd.align.dtan.net import MaxPool


def _pooled_and_gradient(pool, signals, weights):
    signals = signals.detach().clone().requires_grad_()
    pooled = pool(signals)
    (pooled * weights).sum().backward()
    return pooled.detach(), signals.grad


@pytest.mark.parametrize(("kernel", "stride", "dtype"), [(3, 2, torch.float32), (3, 3, torch.float32),
                                                         (3, 2, torch.float64), (4, 1, torch.float32)])
def test_max_pool_equals_torchs_with_ties_bit_for_bit(kernel, stride, dtype):
    generator = torch.Generator().manual_seed(kernel * 10 + stride)
    # few distinct values: most windows hold ties, and samples shared by two windows are often the maximum of both
    signals = torch.randint(-2, 3, (3, 4, 29), generator=generator).to(dtype) * 0.5
    signals[0, 0, :9] = 1.0  # a run of equal samples
    signals[1, 1, 4] = -0.0
    weights = torch.randn(3, 4, (29 - kernel) // stride + 1, generator=generator, dtype=dtype)
    ours = _pooled_and_gradient(MaxPool(kernel, stride), signals, weights)
    theirs = _pooled_and_gradient(lambda x: torch.nn.functional.max_pool1d(x, kernel, stride), signals, weights)
    for got, expected in zip(ours, theirs, strict=True):
        assert got.dtype == expected.dtype and got.shape == expected.shape
        assert torch.equal(got.view(torch.int64 if dtype == torch.float64 else torch.int32),
                           expected.view(torch.int64 if dtype == torch.float64 else torch.int32))


def test_max_pool_takes_nan_and_infinite_samples_as_torch_does():
    signals = torch.tensor([[[float("nan"), 1.0, float("nan"), 2.0, float("-inf"), float("-inf"), float("-inf"),
                              float("inf"), 3.0, float("nan"), float("nan")]]])
    weights = torch.arange(1.0, 6.0).reshape(1, 1, 5)
    ours = _pooled_and_gradient(MaxPool(3, 2), signals, weights)
    theirs = _pooled_and_gradient(lambda x: torch.nn.functional.max_pool1d(x, 3, 2), signals, weights)
    for got, expected in zip(ours, theirs, strict=True):
        assert torch.equal(got.view(torch.int32), expected.view(torch.int32))
