"""The DTAN network: a 1-D convolutional localization net that predicts a CPA warp per signal, applied recurrently.

The localization net follows the original's layout (three conv / max-pool / ReLU blocks, then a small fully
connected head ending in Tanh); the head's last layer starts near zero, so every warp starts near the identity.
With ``n_recurrences = R`` the net is applied again to the warped signal, and the warps compose:
``out_R(x) = in(psi_1(psi_2(... psi_R(x))))``; the composition is integrated exactly (each flow starts from the
points the next one produced), so the signal is interpolated once, from the input.
"""

from __future__ import annotations

import torch
from torch import nn
from torch.autograd.function import once_differentiable

from lfd.align.dtan.cpab import CPA1D, resample

__all__ = ["CONV_BLOCKS", "DTANNet", "LocalizationNet", "pool_relu", "receptive_field"]

# (out_channels, conv kernel, pool kernel, pool stride) of each block: the original DTAN's kernels and pooling, with
# 32 channels instead of 128/64/64 so that a group of demonstrations trains in seconds on a CPU.
CONV_BLOCKS = ((32, 7, 3, 2), (32, 9, 3, 3), (32, 3, 3, 2))
HIDDEN = 32
HEAD_INIT_SCALE = 1e-3


def _output_length(n_samples: int) -> int:
    length = n_samples
    for _, kernel, pool, stride in CONV_BLOCKS:
        length = length - kernel + 1
        length = (length - pool) // stride + 1 if length >= pool else 0
    return max(length, 0)


def receptive_field() -> int:
    """The fewest samples a signal needs for the localization net to produce an output."""
    n_samples = 1
    while _output_length(n_samples) < 1:
        n_samples += 1
    return n_samples


class _PoolReLU(torch.autograd.Function):
    """``relu(max_pool1d(signals, kernel, stride))`` by the compiled CPU kernels of :mod:`lfd.align.dtan._pool_kernel`:
    the same values and gradients as torch's two operations, bit for bit."""

    @staticmethod
    def forward(ctx, signals: torch.Tensor, kernel: int, stride: int) -> torch.Tensor:
        from lfd.align.dtan._pool_kernel import pool_relu_forward

        out, indices = pool_relu_forward(signals.detach().contiguous().numpy(), kernel, stride)
        out = torch.from_numpy(out)
        ctx.save_for_backward(out)
        ctx.indices, ctx.n_samples = indices, signals.shape[-1]
        return out

    @staticmethod
    @once_differentiable
    def backward(ctx, grad: torch.Tensor):
        from lfd.align.dtan._pool_kernel import pool_relu_backward

        (out,) = ctx.saved_tensors
        grad = pool_relu_backward(grad.contiguous().numpy(), out.numpy(), ctx.indices, ctx.n_samples)
        return torch.from_numpy(grad), None, None


def pool_relu(signals: torch.Tensor, kernel: int, stride: int) -> torch.Tensor:
    """``relu(max_pool1d(signals, kernel, stride))``, on the CPU in one compiled pass each way (the first maximum of
    a window takes its gradient, as in torch), elsewhere by torch.

    Parameters
    ----------
    signals : tensor, shape (n_signals, n_channels, n_samples)

    Returns
    -------
    tensor, shape (n_signals, n_channels, (n_samples - kernel) // stride + 1)
    """
    if signals.device.type != "cpu":
        return torch.relu(nn.functional.max_pool1d(signals, kernel, stride))
    return _PoolReLU.apply(signals, kernel, stride)


class LocalizationNet(nn.Module):
    """Predict CPA parameters ``theta`` from signals.

    Parameters
    ----------
    n_channels : int
        Channels (spatial dimensions) of the signals.
    n_samples : int
        Samples per signal, at least :func:`receptive_field`.
    theta_dim : int
        Size of each parameter vector.
    """

    def __init__(self, n_channels: int, n_samples: int, theta_dim: int) -> None:
        super().__init__()
        if n_samples < receptive_field():
            raise ValueError(
                f"dtan: signals of {n_samples} samples are shorter than the localization net's receptive field "
                f"({receptive_field()} samples)"
            )
        layers: list[nn.Module] = []
        channels = n_channels
        for out_channels, kernel, pool, stride in CONV_BLOCKS:
            layers += [nn.Conv1d(channels, out_channels, kernel), nn.MaxPool1d(pool, stride), nn.ReLU()]
            channels = out_channels
        self.features = nn.Sequential(*layers, nn.Flatten())
        self.head = nn.Sequential(
            nn.Linear(channels * _output_length(n_samples), HIDDEN), nn.ReLU(), nn.Linear(HIDDEN, theta_dim), nn.Tanh()
        )
        last = self.head[2]
        nn.init.uniform_(last.weight, -HEAD_INIT_SCALE, HEAD_INIT_SCALE)
        nn.init.zeros_(last.bias)

    def forward(self, signals: torch.Tensor) -> torch.Tensor:
        """``signals`` (n_signals, n_channels, n_samples) -> ``theta`` (n_signals, theta_dim).

        ``features`` runs block by block: each convolution, then its pooling and ReLU as one :func:`pool_relu`
        (the same values and gradients as the two modules).
        """
        features = signals
        for block in range(len(CONV_BLOCKS)):
            conv, pool = self.features[3 * block], self.features[3 * block + 1]
            features = pool_relu(conv(features), pool.kernel_size, pool.stride)
        return self.head(self.features[-1](features))


class DTANNet(nn.Module):
    """Localization net + CPAB warp + resampling, applied ``n_recurrences`` times.

    Parameters
    ----------
    n_channels : int
        Channels of the signals.
    n_samples : int
        Samples per signal (on the uniform grid of [0, 1]).
    n_cells : int
        Cells of the CPA tessellation, at least 2.
    zero_boundary : bool
        Warps keep the end points.
    n_recurrences : int
        How many times the net is applied, at least 1.
    """

    def __init__(
        self, n_channels: int, n_samples: int, n_cells: int = 16, zero_boundary: bool = True, n_recurrences: int = 1
    ) -> None:
        super().__init__()
        if n_recurrences < 1:
            raise ValueError(f"dtan: n_recurrences must be at least 1, got {n_recurrences}")
        self.cpa = CPA1D(n_cells, zero_boundary)
        self.localization = LocalizationNet(n_channels, n_samples, self.cpa.theta_dim)
        self.n_recurrences = n_recurrences

    def forward(self, signals: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor, torch.Tensor]:
        """Warp a batch of signals.

        Parameters
        ----------
        signals : tensor, shape (n_signals, n_channels, n_samples)

        Returns
        -------
        aligned : tensor, shape (n_signals, n_channels, n_samples)
            ``signals`` read at ``positions``.
        positions : tensor, shape (n_signals, n_samples)
            The composed warp on the grid: where in the input each output sample is read, in [0, 1].
        thetas : tensor, shape (n_signals, n_recurrences, theta_dim)
        """
        grid = self.cpa.grid(signals.shape[-1])
        current = signals
        thetas: list[torch.Tensor] = []
        positions = grid.expand(signals.shape[0], -1)
        for _ in range(self.n_recurrences):
            thetas.append(self.localization(current))
            positions = grid.expand(signals.shape[0], -1)
            for theta in reversed(thetas):
                positions = self.cpa.integrate(theta, positions)
            current = resample(signals, positions)
        return current, positions, torch.stack(thetas, dim=1)
