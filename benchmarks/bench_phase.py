"""The phase estimator (lfd.online.PhaseEstimator) against the true phase on synthetic data, and its latency.

The skill is the true path of lfd's synthetic co-manipulation data (``truth``, 1000 points); the streams follow it
with a known phase (normalized arc length):

- **pauses**: ``make_comanipulation``'s demos (uneven speed, about 30 % of the time paused), its ``meta["phase"]``;
- **noise**: the same with 5 mm of Gaussian noise on every coordinate (the path spans about 0.2 m);
- **backtracking**: forward to 0.6, back to 0.35, forward to the end, 1 mm of noise;
- **start off the path**: 3 cm beside the start for the first 10 % of the samples, then on it (error counted from
  the first sample on the path).

Errors are ``|phase - true phase|`` (mean, 95th percentile, max over all samples of all streams); latency is the
time of one ``update`` (Python call included), median and 99th percentile. Writes the table to docs/online.md.
Run: ``nice -n 10 .venv/bin/python benchmarks/bench_phase.py``.
"""

from __future__ import annotations

import argparse
import os
import time
from pathlib import Path

import numpy as np

from lfd.datasets import make_comanipulation
from lfd.online import PhaseEstimator

DOCS = Path(__file__).resolve().parents[1] / "docs" / "online.md"


def _on(truth: np.ndarray, phase: np.ndarray) -> np.ndarray:
    s = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(truth, axis=0), axis=1))])
    s /= s[-1]
    return np.column_stack([np.interp(phase, s, truth[:, k]) for k in range(truth.shape[1])])


def scenarios(path: str, seed: int) -> dict[str, tuple[np.ndarray, list[tuple[np.ndarray, np.ndarray, int]]]]:
    """Per scenario: the skill and its streams (positions (n, d), true phase (n,), first sample scored)."""
    rng = np.random.default_rng(seed)
    out = {}
    for name, noise in (("pauses", 1e-6), ("noise 5 mm", 5e-3)):
        demos = make_comanipulation(n_demos=6, n_samples=1500, path=path, noise=noise, seed=seed)
        out[name] = (demos.truth, [(demo.x, phase, 0) for demo, phase in zip(demos, demos.meta["phase"], strict=True)])
    truth = make_comanipulation(n_demos=1, n_samples=100, path=path, seed=seed).truth
    back = np.concatenate([np.linspace(0.0, 0.6, 900), np.linspace(0.6, 0.35, 300), np.linspace(0.35, 1.0, 900)])
    out["backtracking"] = (truth, [(_on(truth, back) + 1e-3 * rng.standard_normal((back.size, truth.shape[1])), back,
                                    0)])
    phase = np.concatenate([np.zeros(150), np.linspace(0.0, 1.0, 1350)])
    x = _on(truth, phase)
    normal = np.array([-np.diff(truth[:2], axis=0)[0, 1], np.diff(truth[:2], axis=0)[0, 0]])
    x[:150] += 0.03 * normal / np.linalg.norm(normal)
    out["start off the path"] = (truth, [(x, phase, 150)])
    return out


def measure(skill, streams, monotone: bool):
    errors, latencies = [], []
    estimator = PhaseEstimator(skill, monotone=monotone)
    clock = time.perf_counter_ns
    for x, truth, first in streams:
        estimator.reset()
        estimates = np.empty(x.shape[0])
        for i in range(x.shape[0]):
            start = clock()
            estimator.update(x[i])
            latencies.append(clock() - start)
            estimates[i] = estimator.phase
        errors.append(np.abs(estimates - truth)[first:])
    return np.concatenate(errors), np.array(latencies) / 1e3


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--paths", nargs="+", default=["figure8", "letter_s"])
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args()
    PhaseEstimator(np.eye(2)).update([0.0, 0.0])  # compile or load the kernel
    lines = [
        "# The phase estimator against the true phase",
        "",
        "Written by `benchmarks/bench_phase.py` (`lfd.online.PhaseEstimator`, window 0.1 of the skill's length). The "
        "skill is the true path of the synthetic data (1000 points); the error is |phase - true phase| over every "
        f"sample of the streams (phase in [0, 1]); latency is one `update` call. Host: {os.cpu_count()} CPUs, load "
        f"{os.getloadavg()[0]:.1f} at the start.",
        "",
        "| path | stream | monotone | samples | mean error | p95 error | max error | latency p50 (us) | "
        "latency p99 (us) |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    for path in args.paths:
        for name, (skill, streams) in scenarios(path, args.seed).items():
            for monotone in (False, True):
                errors, latencies = measure(skill, streams, monotone)
                lines.append(f"| {path} | {name} | {'yes' if monotone else 'no'} | {errors.size} | {errors.mean():.4f} "
                             f"| {np.percentile(errors, 95):.4f} | {errors.max():.4f} | {np.percentile(latencies, 50):.2f} | "
                             f"{np.percentile(latencies, 99):.2f} |")
                print(lines[-1], flush=True)
    DOCS.write_text("\n".join(lines) + "\n")
    print(f"wrote {DOCS}")


if __name__ == "__main__":
    main()
