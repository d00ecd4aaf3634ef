"""The compiled CPU flow of the CPAB warps (lfd.align.dtan._flow_kernel) against the tensor code that CUDA runs:
the same warps and the same gradients, bit for bit, on random fields of every regime (near identity, strong flows
that cross many cells, with and without a zero boundary, points that carry gradients)."""

import pytest
import torch

from lfd.align.dtan.cpab import CPA1D


def _flow_and_gradients(cpa, theta, points, weights, compiled):
    theta = theta.detach().clone().requires_grad_()
    points = points.detach().clone().requires_grad_(points.requires_grad)
    end = cpa.integrate(theta, points, compiled=compiled)
    (end * weights).sum().backward()
    return end.detach(), theta.grad, points.grad


@pytest.mark.parametrize("seed", range(12))
def test_compiled_flow_equals_tensor_flow_bit_for_bit(seed):
    generator = torch.Generator().manual_seed(seed)
    n_cells = (6, 16, 3, 10)[seed % 4]
    cpa = CPA1D(n_cells, zero_boundary=seed % 3 != 0)
    scale = (1e-3, 0.1, 1.0, 3.0)[seed % 4]
    theta = torch.randn(5, cpa.theta_dim, generator=generator) * scale
    if seed % 2:
        points = torch.rand(5, 120, generator=generator).requires_grad_()  # gradients to the points too
    else:
        points = torch.linspace(0.0, 1.0, 120)
    weights = torch.randn(5, 120, generator=generator)
    tensor = _flow_and_gradients(cpa, theta, points, weights, compiled=False)
    compiled = _flow_and_gradients(cpa, theta, points, weights, compiled=True)
    assert (tensor[2] is None) == (not seed % 2)
    for expected, got in zip(tensor, compiled, strict=True):
        if expected is None:
            assert got is None
        else:
            assert got.dtype == expected.dtype
            assert torch.equal(got, expected)


@pytest.mark.parametrize("inclusive", [False, True])
def test_the_knot_search_is_torchs_searchsorted_ties_included(inclusive):
    """Oracle: ``torch.searchsorted(prefix, target, right=inclusive)`` on non-decreasing rows with repeated values,
    at targets equal to entries, between them and beyond both ends."""
    from lfd.align.dtan._flow_kernel import _count_below

    generator = torch.Generator().manual_seed(int(inclusive))
    prefix = torch.randint(0, 4, (6, 9), generator=generator).double().cumsum(1)
    for w in range(prefix.shape[0]):
        for target in torch.cat([prefix[w], prefix[w] + 0.5, torch.tensor([-1.0, float("inf")])]):
            expected = torch.searchsorted(prefix[w], target.reshape(1), right=inclusive).item()
            assert _count_below(prefix.numpy(), w, float(target), inclusive) == expected
