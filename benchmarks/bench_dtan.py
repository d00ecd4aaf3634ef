"""DTAN training speed: one group of 7 demos x 150 samples x 2 channels, 500 epochs (the issue's target: < 5 s on CPU).

The demos are one two-channel signal read through random smooth diffeomorphisms. The first training in a process
pays a one-off start-up (PyTorch kernel initialization); it is reported apart from the steady-state runs. Then, on
the CPU, the CPU time (``time.process_time``, which a busy machine inflates less than wall time) per epoch of the two
configurations that the paper's reproduction trains, conf/align/dtan.yaml (50 epochs) and conf/align/dtan_variance.yaml
(150 epochs in the reproduction), on 2-D and 3-D groups: a training's CPU time less that of a 0-epoch training (net
set-up and the final warps), over its epochs.

    python benchmarks/bench_dtan.py [--device cpu|cuda|auto] [--epochs 500] [--repeats 3]
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import numpy as np
import torch
import yaml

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


CONF = Path(__file__).resolve().parent.parent / "conf" / "align"
# the epochs that scripts/reproduce.py's jobs train each configuration for
REPRODUCTION_EPOCHS = {"dtan": 50, "dtan_variance": 150}
TRAINING_KEYS = ("n_cells", "zero_boundary", "n_recurrences", "lr", "loss", "smoothness_prior", "length_scale",
                 "prior_variance", "seed")


def training_settings(name: str) -> dict:
    """``train_dtan``'s arguments in conf/align/<name>.yaml (its defaults list followed), with the reproduction's
    epochs."""
    node = yaml.safe_load((CONF / f"{name}.yaml").read_text())
    settings: dict = {}
    for parent in node.pop("defaults", []):
        if parent != "_self_":
            settings.update(training_settings(parent))
    settings.update({key: value for key, value in node.items() if key in TRAINING_KEYS})
    settings["epochs"] = REPRODUCTION_EPOCHS[name]
    return settings


def cpu_ms_per_epoch(signals: np.ndarray, settings: dict, repeats: int) -> list[float]:
    """CPU ms per epoch of ``repeats`` trainings: each training's CPU time less a 0-epoch training's."""
    times = []
    for _ in range(repeats):
        start = time.process_time()
        train_dtan(signals, **{**settings, "epochs": 0})
        fixed = time.process_time() - start
        start = time.process_time()
        train_dtan(signals, **settings)
        times.append(1e3 * (time.process_time() - start - fixed) / settings["epochs"])
    return times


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
    if device.type != "cpu":
        return
    third = np.concatenate([signals, signals[:, :, :1] * signals[:, :, 1:]], axis=2)
    for name in REPRODUCTION_EPOCHS:
        settings = training_settings(name)
        for group in (signals, third):
            times = cpu_ms_per_epoch(group, settings, args.repeats)
            print(f"conf/align/{name}.yaml ({settings['n_cells']} cells, {settings['loss']}, {settings['epochs']} "
                  f"epochs), {' x '.join(map(str, group.shape))}: {np.median(times):.2f} ms/epoch of CPU, median of "
                  f"{args.repeats} (min {min(times):.2f})")


if __name__ == "__main__":
    main()
