"""Training a DTAN on one group of equal-length signals: losses, smoothness prior, Adam, device choice.

The objective is a data term plus, unless turned off, the Gaussian smoothness prior on every predicted ``theta``
(:meth:`~lfd.align.dtan.cpab.CPA1D.prior_precision`), averaged over the signals and summed over recurrences:

- ``loss="variance"`` (the DTAN objective): the within-class variance of the aligned signals, the variance across
  signals at each sample and channel, averaged;
- ``loss="mse_input"`` (the SS/DTAN script of Braglia et al., which has no prior): ``MSE(output, input)``, which
  keeps warps near the identity.

Signals are standardized per channel (over all signals and samples) before they reach the net, so the data term
does not depend on the unit (m, mm, unit box); the learned warps are then applied to the signals as given.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import torch

from lfd._progress import bar
from lfd.align.dtan.cpab import resample
from lfd.align.dtan.net import DTANNet, receptive_field

__all__ = ["LOSSES", "DTANTraining", "resolve_device", "train_dtan"]

LOSSES = ("variance", "mse_input")


class _FusedAdam:
    """``torch.optim.Adam(params, lr, fused=True)`` with its defaults, through torch's fused kernel.

    The same kernel, called as ``torch.optim.adam``'s fused path calls it, on the same state (zero moments, a float32
    step count on the parameter's device), so the same bits (tested against the class). The class itself imports
    ``torch._dynamo`` (about 850 modules, 1.3 s of CPU) on its first ``add_param_group``, ``zero_grad`` and ``step``
    in every process, which made DTAN the one method whose first call cost far more than its warm call. The
    functional path groups the tensors and adds 1 to each parameter's step tensor apart (a dozen small operations a
    step); here the parameters that have taken as many steps share one step tensor, made with its new count.
    """

    def __init__(self, params: list[torch.nn.Parameter], lr: float) -> None:
        self.params = [p for p in params if p.requires_grad]
        self.lr = lr
        # per parameter: steps taken, first and second moments
        self.state: dict[int, tuple[int, torch.Tensor, torch.Tensor]] = {}

    def zero_grad(self) -> None:
        for p in self.params:
            p.grad = None

    @torch.no_grad()
    def step(self) -> None:
        groups: dict[tuple[torch.device, torch.dtype, int], list[torch.nn.Parameter]] = {}
        for p in self.params:
            if p.grad is None:
                continue
            count, first, second = self.state.get(id(p)) or (0, torch.zeros_like(p), torch.zeros_like(p))
            self.state[id(p)] = (count + 1, first, second)
            groups.setdefault((p.device, p.dtype, count + 1), []).append(p)
        for (device, _, count), live in groups.items():
            # a float32 step count, as torch's (the count is exact in float32 below 2^24 steps)
            steps = [torch.tensor(float(count), dtype=torch.float32, device=device)] * len(live)
            torch._fused_adam_(
                live, [p.grad for p in live], [self.state[id(p)][1] for p in live],
                [self.state[id(p)][2] for p in live], [], steps, amsgrad=False, lr=self.lr, beta1=0.9,
                beta2=0.999, weight_decay=0.0, eps=1e-8, maximize=False, grad_scale=None, found_inf=None,
            )


def resolve_device(device: str | torch.device) -> torch.device:
    """``"cpu"``, ``"cuda"`` (or ``"cuda:N"``), or ``"auto"`` (cuda when available) as a torch device.

    Raises ``ValueError`` for CUDA where no CUDA device exists, before anything is built.
    """
    name = str(device)
    if name == "auto":
        return torch.device("cuda" if torch.cuda.is_available() else "cpu")
    if name == "cpu":
        return torch.device("cpu")
    if name.startswith("cuda"):
        if not torch.cuda.is_available():
            raise ValueError(f"dtan: device {name!r} asked for, but CUDA is not available here; use 'cpu' or 'auto'")
        return torch.device(name)
    raise ValueError(f"dtan: device must be 'cpu', 'cuda' or 'auto', got {device!r}")


@dataclass(frozen=True, eq=False)
class DTANTraining:
    """A trained DTAN and what it did to its signals.

    Attributes
    ----------
    aligned : array, shape (n_signals, n_samples, n_channels)
        The input signals read through their warps.
    positions : array, shape (n_signals, n_samples)
        The warps on the grid ``linspace(0, 1, n_samples)``: where each aligned sample was read.
    thetas : array, shape (n_signals, n_recurrences, theta_dim)
        The CPA parameters the net predicted.
    loss_history : array, shape (epochs,)
        Total loss (data term + prior) at each epoch, before its update.
    net : DTANNet
        The trained network, on the CPU, in float32.
    """

    aligned: np.ndarray
    positions: np.ndarray
    thetas: np.ndarray
    loss_history: np.ndarray
    net: DTANNet


def train_dtan(
    signals: np.ndarray,
    n_cells: int = 16,
    zero_boundary: bool = True,
    n_recurrences: int = 1,
    epochs: int = 500,
    lr: float = 1e-3,
    loss: str = "variance",
    smoothness_prior: bool = True,
    length_scale: float = 0.1,
    prior_variance: float = 100.0,
    device: str = "cpu",
    seed: int = 0,
    progress: bool = False,
) -> DTANTraining:
    """Train a DTAN on one group of signals (full batch, Adam) and warp them.

    Parameters
    ----------
    signals : array, shape (n_signals, n_samples, n_channels)
        Equal-length signals on a uniform grid of [0, 1]; at least 2, finite, ``n_samples >= receptive_field()``.
    n_cells : int
        Cells of the CPA tessellation, at least 2.
    zero_boundary : bool
        Warps keep the end points.
    n_recurrences : int
        Applications of the localization net.
    epochs : int
        Adam steps (each on the whole group).
    lr : float
        Adam learning rate.
    loss : {"variance", "mse_input"}
        Data term (see the module docstring).
    smoothness_prior : bool
        Add the smoothness prior to the data term.
    length_scale, prior_variance : float
        The smoothness prior (:meth:`~lfd.align.dtan.cpab.CPA1D.prior_precision`).
    device : {"cpu", "cuda", "auto"}
        Where to train.
    seed : int
        Seeds the net's initialization; on the CPU the result is then reproducible bit for bit.
    progress : bool
        Show a tqdm progress bar over epochs.

    Returns
    -------
    DTANTraining
    """
    signals = np.asarray(signals, dtype=np.float64)
    if signals.ndim != 3:
        raise ValueError(f"dtan: signals must be (n_signals, n_samples, n_channels), got shape {signals.shape}")
    n_signals, n_samples, _ = signals.shape
    if n_signals < 2:
        raise ValueError(f"dtan: {n_signals} signal(s); aligning needs at least 2")
    bad = ~np.isfinite(signals).all(axis=(1, 2))
    if bad.any():
        raise ValueError(f"dtan: signal {int(np.argmax(bad))} has NaN or infinite values")
    if n_samples < receptive_field():
        raise ValueError(
            f"dtan: signals of {n_samples} samples are shorter than the localization net's receptive field "
            f"({receptive_field()} samples)"
        )
    if loss not in LOSSES:
        raise ValueError(f"dtan: loss must be one of {LOSSES}, got {loss!r}")
    if epochs < 0 or lr <= 0:
        raise ValueError(f"dtan: needs epochs >= 0 and lr > 0, got epochs={epochs}, lr={lr}")
    target = resolve_device(device)

    deterministic = (torch.are_deterministic_algorithms_enabled(), torch.is_deterministic_algorithms_warn_only_enabled())
    fill = torch._C._get_deterministic_fill_uninitialized_memory()
    threads = torch.get_num_threads()
    if target.type == "cpu":
        # Deterministic kernels, and one thread: the tensors are small, so threads only add overhead and contention.
        # torch's own switch, less its update of the inductor config: torch.use_deterministic_algorithms imports
        # torch._inductor and torch._dynamo (1.3 s of CPU in every process), which lfd never uses. Without filling
        # every new tensor with NaN (the switch's default, a debugging aid: ~90 fills an epoch); no kernel here reads
        # memory it has not written, so the values are the same.
        torch._C._set_deterministic_algorithms(True, warn_only=False)
        torch._C._set_deterministic_fill_uninitialized_memory(False)
        torch.set_num_threads(1)
    # On the CPU the native convolutions beat oneDNN's on tensors this small (fixed per-call costs dominate).
    convolutions = torch.backends.mkldnn.flags(
        enabled=target.type != "cpu", deterministic=None, allow_tf32=None, fp32_precision=None
    )
    try:
        with convolutions:
            with torch.random.fork_rng(devices=[]):
                # the CPU generator, which builds the net (torch.manual_seed would also queue seeds for CUDA, XPU and
                # MTIA, capturing a stack trace for each: 1.3 ms of CPU a training)
                torch.default_generator.manual_seed(seed)
                net = DTANNet(signals.shape[2], n_samples, n_cells, zero_boundary, n_recurrences)
            net = net.to(target)
            precision = net.cpa.prior_precision(length_scale, prior_variance)
            scale = signals.std(axis=(0, 1))
            standard = (signals - signals.mean(axis=(0, 1))) / np.where(scale > 0, scale, 1.0)
            inputs = torch.as_tensor(standard.transpose(0, 2, 1), dtype=torch.float32, device=target).contiguous()
            optimizer = _FusedAdam(list(net.parameters()), lr=lr)
            history = np.empty(epochs)
            for epoch in bar(range(epochs), desc="dtan", disable=not progress, leave=False):
                optimizer.zero_grad()
                aligned, _, thetas = net(inputs)
                if loss == "variance":
                    data = aligned.var(dim=0, unbiased=False).mean()
                else:
                    data = torch.mean((aligned - inputs) ** 2)
                total = data
                if smoothness_prior:
                    total = total + torch.einsum("nri,ij,nrj->n", thetas, precision, thetas).mean()
                total.backward()
                optimizer.step()
                history[epoch] = float(total.detach())
            with torch.no_grad():
                _, positions, thetas = net(inputs)
                positions64 = positions.double()
                original = torch.as_tensor(signals.transpose(0, 2, 1), dtype=torch.float64, device=target)
                warped = resample(original, positions64)
    finally:
        torch._C._set_deterministic_algorithms(deterministic[0], warn_only=deterministic[1])
        torch._C._set_deterministic_fill_uninitialized_memory(fill)
        torch.set_num_threads(threads)
    return DTANTraining(
        aligned=warped.cpu().numpy().transpose(0, 2, 1).copy(),
        positions=positions64.cpu().numpy(),
        thetas=thetas.double().cpu().numpy(),
        loss_history=history,
        net=net.cpu(),
    )
