"""DTAN training speed: one group of 7 demos x 150 samples x 2 channels, 500 epochs (the issue's target: < 5 s on CPU).

The demos are one two-channel signal read through random smooth diffeomorphisms. The first training in a process
pays a one-off start-up (PyTorch kernel initialization); it is reported apart from the steady-state runs.

    python benchmarks/bench_dtan.py [--device cpu|cuda|auto] [--epochs 500] [--repeats 3]
"""

from __future__ import annotations

import argparse
import time

import numpy as np
import torch

from lfd.align.dtan import resolve_device, train_dtan


def warped_group(n_demos: int = 7, n_points: int = 150, seed: int = 0) -> np.ndarray:
    """(n_demos, n_points, 2) signals: a wave with a bump and a broad bump, each through its own smooth warp."""
    rng = np.random.default_rng(seed)
    grid = np.linspace(0.0, 1.0, n_points)
    demos = []
    for first, second in zip(rng.uniform(-0.6, 0.6, n_demos), rng.uniform(-0.3, 0.3, n_demos), strict=True):
        u = grid + first * np.sin(np.pi * grid) / np.pi + second * np.sin(2 * np.pi * grid) / (2 * np.pi)
        demos.append(np.stack([np.sin(2 * np.pi * u) + np.exp(-(((u - 0.3) / 0.05) ** 2)),
                               np.exp(-(((u - 0.7) / 0.08) ** 2))], axis=1))
    return np.stack(demos)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--device", default="cpu")
    parser.add_argument("--epochs", type=int, default=500)
    parser.add_argument("--repeats", type=int, default=3)
    args = parser.parse_args()
    device = resolve_device(args.device)
    name = torch.cuda.get_device_name(device) if device.type == "cuda" else f"CPU ({torch.get_num_threads()} threads available)"
    signals = warped_group()

    start = time.perf_counter()
    train_dtan(signals, epochs=1, device=str(device))
    print(f"device: {name}; torch {torch.__version__}")
    print(f"start-up (first 1-epoch training in the process): {time.perf_counter() - start:.2f} s")
    times = []
    for _ in range(args.repeats):
        start = time.perf_counter()
        result = train_dtan(signals, epochs=args.epochs, device=str(device))
        if device.type == "cuda":
            torch.cuda.synchronize(device)
        times.append(time.perf_counter() - start)
    cut = 1.0 - result.aligned.var(axis=0).mean() / signals.var(axis=0).mean()
    print(f"7 demos x 150 samples x 2 channels, {args.epochs} epochs: "
          f"{np.median(times):.2f} s median of {args.repeats} (min {min(times):.2f} s, "
          f"{1e3 * np.median(times) / args.epochs:.1f} ms/epoch); within-class variance cut {100 * cut:.1f} %")


if __name__ == "__main__":
    main()
