"""The distances every metrics row computes, lfd's compiled kernels beside the library calls they equal.

d_DTW (``lfd.metrics.dtw_score``, root form) beside ``tslearn.metrics.dtw``, and d_H (``lfd.metrics.hausdorff``)
beside ``max(scipy.spatial.distance.directed_hausdorff(a, b)[0], directed_hausdorff(b, a)[0])``, at the sizes of the
reproduction's rows: a 150-point barycenter against a 10,417-sample AutoLab-like recording (T3, F6, F7b), 1000 x 1000
(T2's 1000-point curves) and 150 x 100 (a barycenter against SS samples). The inputs are smooth 3-D (or 2-D) curves
with noise. Best-of-N CPU time a call (one core: no kernel runs threads), the ns a cell of the DTW, and whether the
numbers are equal (d_H to the bit; d_DTW to 1e-12, tslearn's square root taken on the same sum).

    python benchmarks/bench_metrics_kernels.py [--repeats 5]
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from lfd.metrics import dtw_score, hausdorff

SIZES = [(150, 10_417, 3), (1000, 1000, 2), (150, 100, 2)]


def _curve(n: int, n_dims: int, rng: np.random.Generator) -> np.ndarray:
    u = np.linspace(0.0, 6.0, n)
    return np.column_stack([np.cos(u), np.sin(u), 0.1 * u][:n_dims]) + rng.normal(0.0, 1e-3, (n, n_dims))


def _best(function, repeats: int) -> float:
    calls = 1
    while True:  # enough calls that one timing lasts 20 ms
        start = time.process_time()
        for _ in range(calls):
            function()
        if time.process_time() - start > 0.02:
            break
        calls *= 4
    times = []
    for _ in range(repeats):
        start = time.process_time()
        for _ in range(calls):
            function()
        times.append((time.process_time() - start) / calls)
    return min(times)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=5)
    args = parser.parse_args()
    from scipy.spatial.distance import directed_hausdorff
    from tslearn.metrics import dtw

    rng = np.random.default_rng(0)
    print("| sizes | d_DTW lfd [ms] | ns a cell | tslearn [ms] | equal | d_H lfd [ms] | scipy [ms] | equal |")
    print("|---|---|---|---|---|---|---|---|")
    for n_a, n_b, n_dims in SIZES:
        a, b = _curve(n_a, n_dims, rng), _curve(n_b, n_dims, rng)
        dtw_score(a[:3], b[:3]), hausdorff(a[:3], b[:3]), dtw(a[:3], b[:3])  # compiled or loaded before timing
        ours, theirs = dtw_score(a, b, root=True), dtw(a, b)
        d_h = max(directed_hausdorff(a, b)[0], directed_hausdorff(b, a)[0])
        times = [_best(lambda: dtw_score(a, b, root=True), args.repeats), _best(lambda: dtw(a, b), args.repeats),
                 _best(lambda: hausdorff(a, b), args.repeats),
                 _best(lambda: max(directed_hausdorff(a, b)[0], directed_hausdorff(b, a)[0]), args.repeats)]
        print(f"| {n_a} x {n_b} x {n_dims} | {times[0] * 1e3:.3f} | {times[0] / (n_a * n_b) * 1e9:.2f} | "
              f"{times[1] * 1e3:.3f} | {abs(ours - theirs) <= 1e-12 * theirs} | {times[2] * 1e3:.3f} | "
              f"{times[3] * 1e3:.3f} | {hausdorff(a, b) == d_h} |")


if __name__ == "__main__":
    main()
