"""Compiled spatial sampling beside a plain-Python transcription of Algorithm 1 and beside the memory floor, on AutoLab
symbol 17; pose spatial sampling's throughput.

Prints, for delta = 0.001 and 0.01 m: the time of each form over the six recordings, the speed-up, the throughput in
input samples per second on one core, the batched form's time on 1 and on all cores, and SS's time over the memory
floor (one numpy pass, ``t.sum()`` and ``x.sum()``, reading the same bytes), timed side by side in one loop with the
compiled pass alone (the same call with its output buffers given), which splits SS's time into the pass and the Python
call around it.
Then pose SS (the six position recordings with an orientation path that turns with them, lam = 0.05 m/rad) in input
samples per second on one core.

    python benchmarks/bench_spatial_sampling.py [--root AUTOLAB_ROOT]
"""

from __future__ import annotations

import argparse
import math
import time
from pathlib import Path

import numba
import numpy as np
from scipy.spatial.transform import Rotation

import lfd
from lfd.datasets import load_autolab
from lfd.sampling.reference import python_spatial_sampling
from lfd.sampling.spatial import _compiled_pass


def side_by_side(functions, repeats: int) -> list[float]:
    """Best time of each function, the functions called in turn within each repeat (same machine state for all)."""
    best = [math.inf] * len(functions)
    for _ in range(repeats):
        for index, function in enumerate(functions):
            start = time.perf_counter()
            function()
            best[index] = min(best[index], time.perf_counter() - start)
    return best


def turning_orientations(x: np.ndarray) -> np.ndarray:
    """Unit quaternions (x, y, z, w) of a rotation that turns with the path: rotation vector = 20 rad/m * (x - x[0])."""
    return Rotation.from_rotvec(20.0 * (x - x[0])).as_quat()


def best_time(function, repeats: int) -> float:
    best = math.inf
    for _ in range(repeats):
        start = time.perf_counter()
        function()
        best = min(best, time.perf_counter() - start)
    return best


def per_output_on_a_line(compiled_pass, repeats: int) -> None:
    """The cost of one output of the compiled pass on a straight line of 60,000 samples, 45 samples a millimetre on
    average, sampled at 1 mm: regular spacing (the CPU predicts where each run of deletions ends) against spacing
    jittered by +-50 % (it cannot), each against the same line with no output (delta = 1 km)."""
    n = 60_000
    for jitter in (0.0, 0.5):
        steps = (1.0 + jitter * np.random.default_rng(0).uniform(-1.0, 1.0, n)) / 45.0 * 1e-3
        x = np.zeros((n, 3))
        x[:, 0] = np.cumsum(steps)
        t = np.arange(n) * 1e-3
        buffers = np.empty(2 * (n + 1)), np.empty((n + 1, 3))  # room for n + 1 outputs' t and s, and their x
        times, counts = [], []
        for delta in (1e3, 1e-3):
            counts.append(compiled_pass(t, x, delta, delta * 1e-3, *buffers, 0, 0)[0])
            times.append(best_time(lambda: compiled_pass(t, x, delta, delta * 1e-3, *buffers, 0, 0), repeats))
        print(f"  on a straight line, spacing {'regular' if jitter == 0 else 'jittered +-50 %'}: "
              f"{(times[1] - times[0]) / (counts[1] - counts[0]) * 1e9:.0f} ns an output ({counts[1]} outputs)")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--root", type=Path, default=None, help="AutoLab root folder (default: symbol 17 shipped with lfd)")
    parser.add_argument("--repeats", type=int, default=200, help="timing repeats of the compiled forms (best kept)")
    args = parser.parse_args()

    (symbol,) = load_autolab(args.root, symbols=[17])
    compiled_pass = _compiled_pass()  # the kernel as spatial_sampling calls it, past numba's dispatcher
    ts, xs = [demo.t for demo in symbol], [demo.x for demo in symbol]
    n_samples = sum(len(x) for x in xs)
    cores = numba.config.NUMBA_NUM_THREADS
    print(f"AutoLab symbol {symbol.name}: {len(xs)} recordings, {n_samples} samples in all; numba threads: {cores}")
    passes = {}
    for delta in (0.001, 0.01):
        tolerance = delta * 1e-3
        # compile, and check the two forms agree before timing them
        for t, x in zip(ts, xs, strict=True):
            reference_t, reference_x = python_spatial_sampling(t, x, delta, tolerance)
            compiled = lfd.spatial_sampling(t, x, delta, tolerance)
            assert len(compiled) == len(reference_x) and np.allclose(compiled.x, reference_x, atol=1e-12)
        lfd.spatial_sampling_batch(ts, xs, delta, tolerance)

        python_time = best_time(lambda: [python_spatial_sampling(t, x, delta, tolerance) for t, x in zip(ts, xs)], 3)
        numba.set_num_threads(1)
        compiled_time = best_time(lambda: [lfd.spatial_sampling(t, x, delta, tolerance) for t, x in zip(ts, xs)],
                                  args.repeats)
        batch_one = best_time(lambda: lfd.spatial_sampling_batch(ts, xs, delta, tolerance), args.repeats)
        buffers = [(np.empty(2 * (len(x) + 1)), np.empty((len(x) + 1, 3))) for x in xs]
        floor_time, ss_time, pass_time = side_by_side(
            [
                lambda: [(t.sum(), x.sum()) for t, x in zip(ts, xs)],
                lambda: [lfd.spatial_sampling(t, x, delta, tolerance) for t, x in zip(ts, xs)],
                lambda: [compiled_pass(t, x, delta, tolerance, *out, 0, 0) for t, x, out in zip(ts, xs, buffers)],
            ],
            args.repeats,
        )
        n_out = sum(len(lfd.spatial_sampling(t, x, delta, tolerance)) for t, x in zip(ts, xs))
        numba.set_num_threads(cores)
        batch_all = best_time(lambda: lfd.spatial_sampling_batch(ts, xs, delta, tolerance), args.repeats)
        print(
            f"delta={delta:g} m: python {python_time * 1e3:.1f} ms, compiled {compiled_time * 1e3:.3f} ms "
            f"-> speed-up {python_time / compiled_time:.0f}x, {n_samples / compiled_time:.3g} samples/s on one core; "
            f"batched {batch_one * 1e3:.3f} ms on 1 thread, {batch_all * 1e3:.3f} ms on {cores} "
            f"({batch_one / batch_all:.2f}x)"
        )
        print(
            f"  memory floor (t.sum(), x.sum() per recording) {floor_time * 1e6:.1f} us, SS {ss_time * 1e6:.1f} us "
            f"side by side: SS / floor = {ss_time / floor_time:.2f}x (target <= 2x); per recording "
            f"{ss_time / len(xs) * 1e6:.1f} us vs {floor_time / len(xs) * 1e6:.1f} us"
        )
        print(
            f"  of which the compiled pass (checks and {n_out} outputs, buffers given) {pass_time * 1e6:.1f} us = "
            f"{pass_time / floor_time:.2f}x the floor; the Python call around it (array checks, 2 buffers, 3 views, "
            f"the result) {(ss_time - pass_time) / len(xs) * 1e6:.1f} us per recording"
        )
        passes[delta] = pass_time, n_out
    (fine, n_fine), (coarse, n_coarse) = passes[0.001], passes[0.01]
    print(f"  each output of the compiled pass: {(fine - coarse) / (n_fine - n_coarse) * 1e9:.0f} ns "
          f"((pass at 1 mm - pass at 1 cm) / ({n_fine} - {n_coarse}) outputs)")
    per_output_on_a_line(compiled_pass, args.repeats)

    # scaling on a larger batch, where thread start-up is amortised: 64 copies of the six recordings
    many_t, many_x = ts * 64, xs * 64
    numba.set_num_threads(1)
    one = best_time(lambda: lfd.spatial_sampling_batch(many_t, many_x, 0.001), 10)
    numba.set_num_threads(cores)
    every = best_time(lambda: lfd.spatial_sampling_batch(many_t, many_x, 0.001), 10)
    total = n_samples * 64
    print(
        f"batch of {len(many_x)} recordings ({total} samples), delta=0.001: 1 thread {one * 1e3:.1f} ms "
        f"({total / one:.3g} samples/s), {cores} threads {every * 1e3:.1f} ms ({total / every:.3g} samples/s, "
        f"{one / every:.2f}x)"
    )

    # pose SS: the same recordings with an orientation that turns with the path, on one core
    qs = [turning_orientations(x) for x in xs]
    lam = 0.05
    numba.set_num_threads(1)
    for delta in (0.001, 0.01):
        outputs = [lfd.pose_spatial_sampling(t, x, q, delta, lam) for t, x, q in zip(ts, xs, qs)]
        single = best_time(lambda: [lfd.pose_spatial_sampling(t, x, q, delta, lam) for t, x, q in zip(ts, xs, qs)],
                           args.repeats)
        batch = best_time(lambda: lfd.pose_spatial_sampling_batch(ts, xs, qs, delta, lam), args.repeats)
        print(
            f"pose SS, delta={delta:g} m, lam={lam:g} m/rad ({sum(map(len, outputs))} outputs): {single * 1e3:.3f} ms, "
            f"{n_samples / single:.3g} samples/s on one core (target >= 2e7); batched on 1 thread {batch * 1e3:.3f} ms "
            f"({n_samples / batch:.3g} samples/s)"
        )
    numba.set_num_threads(cores)


if __name__ == "__main__":
    main()
