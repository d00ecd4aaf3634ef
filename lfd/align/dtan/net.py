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

__all__ = ["CONV_BLOCKS", "DTANNet", "LocalizationNet", "MaxPool", "receptive_field"]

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


class _MaxPool(torch.autograd.Function):
    """``max_pool1d(signals, kernel, stride)`` by the compiled CPU kernels of :mod:`lfd.align.dtan._pool_kernel`."""

    @staticmethod
    def forward(ctx, signals: torch.Tensor, kernel: int, stride: int) -> torch.Tensor:
        from lfd.align.dtan._pool_kernel import max_pool_forward

        maxima, indices = max_pool_forward(signals.detach().contiguous().numpy(), kernel, stride)
        ctx.indices, ctx.n_samples = indices, signals.shape[-1]
        return torch.from_numpy(maxima)

    @staticmethod
    @once_differentiable
    def backward(ctx, grad: torch.Tensor):
        from lfd.align.dtan._pool_kernel import max_pool_backward

        return torch.from_numpy(max_pool_backward(grad.contiguous().numpy(), ctx.indices, ctx.n_samples)), None, None


class MaxPool(nn.MaxPool1d):
    """``nn.MaxPool1d(kernel, stride)``, on the CPU by a compiled kernel: the same values and gradients bit for bit
    (the first maximum of a window takes its gradient, as in torch), without the 2-D pooling that torch runs for an
    input that needs a gradient. Other devices use torch's pooling."""

    def __init__(self, kernel: int, stride: int) -> None:
        super().__init__(kernel, stride)

    def forward(self, signals: torch.Tensor) -> torch.Tensor:
        """``signals`` (n_signals, n_channels, n_samples) -> (n_signals, n_channels, (n_samples - kernel) // stride
        + 1)."""
        if signals.device.type != "cpu":
            return super().forward(signals)
        return _MaxPool.apply(signals, self.kernel_size, self.stride)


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
            layers += [nn.Conv1d(channels, out_channels, kernel), MaxPool(pool, stride), nn.ReLU()]
            channels = out_channels
        self.features = nn.Sequential(*layers, nn.Flatten())
        self.head = nn.Sequential(
            nn.Linear(channels * _output_length(n_samples), HIDDEN), nn.ReLU(), nn.Linear(HIDDEN, theta_dim), nn.Tanh()
        )
        last = self.head[2]
        nn.init.uniform_(last.weight, -HEAD_INIT_SCALE, HEAD_INIT_SCALE)
        nn.init.zeros_(last.bias)

    def forward(self, signals: torch.Tensor) -> torch.Tensor:
        """``signals`` (n_signals, n_channels, n_samples) -> ``theta`` (n_signals, theta_dim)."""
        return self.head(self.features(signals))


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
