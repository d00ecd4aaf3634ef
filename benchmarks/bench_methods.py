"""Each aligner beside the direct tslearn call on 7 x 1000 x 2 (one LASA shape, time domain).

For EUC, DBA and soft-DTW: the best-of-N wall time of ``Aligner.fit(demos)`` and of the tslearn function on the
stacked positions (LASA demos share their length, so tslearn takes them as they are), and the wrapper's overhead in
percent. DTW-GI and GMR have no tslearn counterpart; their time is printed alone. numba compiles first (not timed).

    python benchmarks/bench_methods.py [--shape Angle] [--repeats 3] [--gamma 1.0]
"""

from __future__ import annotations

import argparse
import logging
import time

import numpy as np
from tslearn.barycenters import dtw_barycenter_averaging, euclidean_barycenter, softdtw_barycenter

from lfd.align import DBA, DTWGI, GMR, Euclidean, SoftDTW
from lfd.datasets import load_lasa


def best_time(function, repeats: int) -> float:
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        function()
        times.append(time.perf_counter() - start)
    return min(times)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--shape", default="Angle")
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--gamma", type=float, default=1.0, help="soft-DTW gamma")
    args = parser.parse_args()
    logging.getLogger("lfd").setLevel(logging.ERROR)  # convergence is printed in the table instead

    (demos,) = load_lasa([args.shape])
    stacked = np.stack([demo.x for demo in demos])
    print(f"LASA '{args.shape}': {stacked.shape[0]} x {stacked.shape[1]} x {stacked.shape[2]}, time domain")
    DBA(max_iter=1).fit(demos[:2])  # compile tslearn's numba kernels outside the timings
    SoftDTW(max_iter=1).fit(demos[:2])

    cases = [
        ("euclidean", Euclidean(), lambda: euclidean_barycenter(stacked), 50 * args.repeats),
        ("dba", DBA(), lambda: dtw_barycenter_averaging(stacked), args.repeats),
        ("softdtw", SoftDTW(gamma=args.gamma), lambda: softdtw_barycenter(stacked, gamma=args.gamma), args.repeats),
        ("dtwgi", DTWGI(), None, 1),
        ("gmr (time)", GMR(), None, args.repeats),
        ("gmr (dtw)", GMR(phase="dtw"), None, 1),
    ]
    print(f"{'method':<12} {'lfd [s]':>10} {'tslearn [s]':>12} {'overhead':>10} {'converged':>10}")
    for name, aligner, direct, repeats in cases:
        converged = aligner.fit(demos).converged
        ours = best_time(lambda aligner=aligner: aligner.fit(demos), repeats)
        if direct is None:
            print(f"{name:<12} {ours:>10.4f} {'-':>12} {'-':>10} {converged!s:>10}")
            continue
        theirs = best_time(direct, repeats)
        overhead = f"{100 * (ours - theirs) / theirs:.1f}%"
        print(f"{name:<12} {ours:>10.4f} {theirs:>12.4f} {overhead:>10} {converged!s:>10}")


if __name__ == "__main__":
    main()
