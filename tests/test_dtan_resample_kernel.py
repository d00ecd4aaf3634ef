"""The compiled CPU resampling of the DTAN signals (lfd.align.dtan._resample_kernel) against the tensor code that CUDA
runs (``resample(..., compiled=False)``, torch's own operations): the same values and the same gradients to the
positions, bit for bit, in float32 and float64, for one to three channels, positions outside [0, 1], on the grid
and at its ends."""

import pytest
import torch

from lfd.align.dtan.cpab import resample

INT = {torch.float32: torch.int32, torch.float64: torch.int64}


def _resampled_and_gradient(signals, positions, weights, compiled):
    positions = positions.detach().clone().requires_grad_()
    out = resample(signals, positions, compiled=compiled)
    (out * weights).sum().backward()
    return out.detach(), positions.grad


@pytest.mark.parametrize(("n_channels", "dtype"), [(1, torch.float32), (2, torch.float32), (3, torch.float32),
                                                   (3, torch.float64)])
def test_compiled_resample_equals_tensor_resample_bit_for_bit(n_channels, dtype):
    generator = torch.Generator().manual_seed(n_channels)
    signals = torch.randn(4, n_channels, 37, generator=generator, dtype=dtype)
    positions = torch.rand(4, 50, generator=generator, dtype=dtype) * 1.2 - 0.1  # some outside [0, 1]
    positions[0, :37] = torch.linspace(0.0, 1.0, 37, dtype=dtype)  # on the grid, both ends included
    positions[1, :3] = torch.tensor([0.0, 1.0, -0.0])
    weights = torch.randn(4, n_channels, 50, generator=generator, dtype=dtype)
    tensor = _resampled_and_gradient(signals, positions, weights, compiled=False)
    compiled = _resampled_and_gradient(signals, positions, weights, compiled=True)
    for got, expected in zip(compiled, tensor, strict=True):
        assert got.dtype == expected.dtype and got.shape == expected.shape
        assert torch.equal(got.view(INT[dtype]), expected.view(INT[dtype]))


def test_the_compiled_resample_refuses_signals_that_need_a_gradient():
    signals = torch.randn(2, 1, 10, requires_grad=True)
    with pytest.raises(ValueError, match="no gradient to the signals"):
        resample(signals, torch.rand(2, 5), compiled=True)
    assert resample(signals, torch.rand(2, 5)).requires_grad  # the default takes the tensor code
