"""The DTW path of two long recordings: lfd's kernel beside ``tslearn.metrics.dtw_path``.

Two 3-D random walks of ``n`` and ``m`` samples (recording-like: smooth, no ties). For each implementation: the
best-of-N CPU time of one call (one core: neither runs threads) in ns a cell, and the peak memory the call adds,
from the process's resident size read every millisecond by a second thread while the call runs (both kernels release
the GIL), in a first call of its own so that the reading does not enter the time and memory freed by an earlier call
does not hide it. Then whether the two paths and costs are
equal. numba compiles first (not timed; tslearn's kernels are compiled in every process, lfd's are cached).

    python benchmarks/bench_dtw_path.py [--n 10000] [--m 10000] [--dims 3] [--repeats 3] [--no-tslearn]
"""

from __future__ import annotations

import argparse
import os
import threading
import time

import numpy as np

from lfd.metrics.dtw import dtw_path

PAGE = os.sysconf("SC_PAGE_SIZE")


def resident_bytes() -> int:
    with open("/proc/self/statm") as statm:
        return int(statm.read().split()[1]) * PAGE


def peak_added(function) -> tuple[object, int]:
    """``function()`` and the most resident memory it added over the size before the call, in bytes."""
    base, peak, done = resident_bytes(), [0], threading.Event()

    def watch() -> None:
        while not done.is_set():
            peak[0] = max(peak[0], resident_bytes())
            time.sleep(0.001)

    watcher = threading.Thread(target=watch)
    watcher.start()
    try:
        result = function()
    finally:
        done.set()
        watcher.join()
    return result, max(peak[0], resident_bytes()) - base


def best_cpu(function, repeats: int) -> float:
    times = []
    for _ in range(repeats):
        start = time.process_time()
        function()
        times.append(time.process_time() - start)
    return min(times)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--n", type=int, default=10_000)
    parser.add_argument("--m", type=int, default=10_000)
    parser.add_argument("--dims", type=int, default=3)
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--no-tslearn", action="store_true", help="lfd's kernel alone (tslearn needs ~18 n m bytes)")
    args = parser.parse_args()

    rng = np.random.default_rng(0)
    a = np.cumsum(rng.standard_normal((args.n, args.dims)), axis=0)
    b = np.cumsum(rng.standard_normal((args.m, args.dims)), axis=0)
    cells = args.n * args.m
    cases = [("lfd", lambda: dtw_path(a, b))]
    if not args.no_tslearn:
        from tslearn.metrics import dtw_path as tslearn_dtw_path

        cases.append(("tslearn", lambda: tslearn_dtw_path(a, b)))
    print(f"{args.n} x {args.m} x {args.dims}, {cells:.3g} cells, best of {args.repeats} (CPU)")
    print(f"{'':<8} {'time [s]':>9} {'ns/cell':>8} {'peak [MB]':>10}")
    results = {}
    for name, function in cases:
        small = (a[:5], b[:5])
        (dtw_path if name == "lfd" else tslearn_dtw_path)(*small)  # compile
        results[name], peak = peak_added(function)  # first: freed memory stays resident for the next calls
        seconds = best_cpu(function, args.repeats)
        print(f"{name:<8} {seconds:>9.3f} {seconds / cells * 1e9:>8.2f} {peak / 1e6:>10.1f}")
    if "tslearn" in results:
        (path, cost), (reference, distance) = results["lfd"], results["tslearn"]
        same = path.tolist() == [list(pair) for pair in reference]
        print(f"same path as tslearn: {same} ({len(path)} pairs); cost {float(np.sqrt(cost))!r} vs {float(distance)!r}")


if __name__ == "__main__":
    main()
