"""Per-sample latency of streaming spatial sampling (lfd.online) on the AutoLab 17 recordings (1 kHz, 3-D).

Each recording is pushed sample by sample (``push(t, x)`` with ``x`` a row of the recording), every push timed with
``time.perf_counter_ns`` for the percentiles; the amortized figures time the loop without a clock per push, in wall
time and in this thread's CPU time (which leaves out the time other processes hold the core). Also: the same samples in chunks of 10 (10 ms of a 1 kHz stream) and pose streams (position and orientation).
The best of ``--repeats`` runs is kept (the least disturbed by other processes). Run:
``nice -n 10 .venv/bin/python benchmarks/bench_online.py``.
"""

from __future__ import annotations

import argparse
import os
import platform
import time

import numpy as np
from scipy.io import loadmat

from lfd.datasets.autolab import SHIPPED_AUTOLAB_ROOT
from lfd.online import PoseStream, SpatialStream


def recordings() -> list[tuple[np.ndarray, np.ndarray]]:
    data = loadmat(SHIPPED_AUTOLAB_ROOT / "Panda_CoManipulation_Data/17/symbol_data.mat")["symbol_data"]
    positions = [np.ascontiguousarray(np.asarray(data[0, i]["pos"], dtype=float).T) for i in range(data.shape[1])]
    return [(np.arange(x.shape[0]) / 1000.0, x) for x in positions]


def _quaternions(n: int) -> np.ndarray:
    angle = np.linspace(0.0, 1.0, n)
    return np.column_stack([np.zeros(n), np.zeros(n), np.sin(angle / 2), np.cos(angle / 2)])


def time_single(stream, samples, pose: bool) -> np.ndarray:
    """Nanoseconds of each push, recordings one after the other (a reset between them)."""
    timings = []
    clock = time.perf_counter_ns
    for t, x, q in samples:
        stream.reset()
        spent = np.empty(t.shape[0], dtype=np.int64)
        times = t.tolist()  # the stream gets Python floats, as a driver would hand them over
        if pose:
            for i in range(t.shape[0]):
                start = clock()
                stream.push(times[i], x[i], q[i])
                spent[i] = clock() - start
        else:
            for i in range(t.shape[0]):
                start = clock()
                stream.push(times[i], x[i])
                spent[i] = clock() - start
        timings.append(spent)
    return np.concatenate(timings)


def time_loop(stream, samples, size: int | None) -> tuple[float, float]:
    """Nanoseconds per sample, wall and CPU (``time.thread_time_ns``: this thread's, so time spent preempted by
    other processes does not count), pushed one by one (``size=None``) or in chunks of ``size``, no clock per push."""
    wall, cpu, count = 0, 0, 0
    for t, x, _ in samples:
        stream.reset()
        times = t.tolist()
        start, start_cpu = time.perf_counter_ns(), time.thread_time_ns()
        if size is None:
            for i in range(t.shape[0]):
                stream.push(times[i], x[i])
        else:
            for a in range(0, t.shape[0], size):
                stream.push(t[a : a + size], x[a : a + size])
        wall += time.perf_counter_ns() - start
        cpu += time.thread_time_ns() - start_cpu
        count += t.shape[0]
    return wall / count, cpu / count


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--delta", type=float, default=1e-3, help="spatial step, m (default 1 mm)")
    parser.add_argument("--repeats", type=int, default=5)
    args = parser.parse_args()
    samples = [(t, x, _quaternions(t.shape[0])) for t, x in recordings()]
    n_samples = sum(t.shape[0] for t, _, _ in samples)
    position, pose = SpatialStream(3, args.delta), PoseStream(3, args.delta, lam=0.1)
    for stream, is_pose in ((position, False), (pose, True)):  # compile or load the kernels, warm the caches
        time_single(stream, samples[:1], is_pose)
    rows = []
    for name, stream, is_pose in (("positions", position, False), ("poses (lam 0.1 m/rad)", pose, True)):
        best = min((time_single(stream, samples, is_pose) for _ in range(args.repeats)), key=lambda spent: spent.sum())
        rows.append((name, best.sum() / best.size / 1e3, *(np.percentile(best, [50, 99]) / 1e3), best.max() / 1e3))
    loops = {size: [time_loop(position, samples, size) for _ in range(args.repeats)] for size in (None, 10)}
    amortized = {size: (min(wall for wall, _ in runs) / 1e3, min(cpu for _, cpu in runs) / 1e3)
                 for size, runs in loops.items()}
    print(f"# streaming SS, AutoLab 17: {len(samples)} recordings, {n_samples} samples at 1 kHz, delta = "
          f"{args.delta * 1e3:g} mm; best of {args.repeats}; {platform.processor() or platform.machine()}, "
          f"{os.cpu_count()} CPUs, load {os.getloadavg()[0]:.1f}")
    print("| stream | amortized wall (us/sample) | amortized CPU (us/sample) | p50 (us) | p99 (us) | max (us) |")
    print("|---|---|---|---|---|---|")
    wall, cpu = amortized[None]
    print(f"| positions, one sample a push, no clock per push | {wall:.2f} | {cpu:.2f} | | | |")
    for name, mean, p50, p99, worst in rows:
        print(f"| {name}, one sample a push, clocked | {mean:.2f} | | {p50:.2f} | {p99:.2f} | {worst:.1f} |")
    wall, cpu = amortized[10]
    print(f"| positions, chunks of 10 samples | {wall:.3f} | {cpu:.3f} | | | |")


if __name__ == "__main__":
    main()
