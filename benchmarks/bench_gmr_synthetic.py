"""SS/GMR against TIME/GMR on synthetic co-manipulation data: the barycenter's error against the TRUE path.

For each seed, ``make_comanipulation`` replays one known path with random timing laws, pauses and sensor noise;
TIME/GMR fits the raw recordings on normalized time, SS/GMR the spatially sampled ones on normalized arc length
(both with the authors' GMM settings). Prints, per seed and as mean +- std over the seeds, the Hausdorff distance
and the DTW score of each barycenter to the true path, and how often SS/GMR is the closer one.

    python benchmarks/bench_gmr_synthetic.py [--seeds 10] [--delta 0.005] [--path figure8]
"""

from __future__ import annotations

import argparse
import logging

import numpy as np

import lfd
from lfd.align import GMR
from lfd.align.gmr import PAPER
from lfd.datasets import make_comanipulation
from lfd.metrics import dtw_score, hausdorff


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, default=10)
    parser.add_argument("--delta", type=float, default=0.005, help="SS step in metres (the paper's AutoLab value)")
    parser.add_argument("--path", default="figure8")
    parser.add_argument("--n-demos", type=int, default=6)
    args = parser.parse_args()
    logging.getLogger("lfd").setLevel(logging.ERROR)

    rows = []
    print(f"path '{args.path}', {args.n_demos} demos, SS delta = {args.delta} m; errors against the true path")
    print(f"{'seed':>4} {'TIME d_H [m]':>13} {'SS d_H [m]':>11} {'TIME d_DTW':>11} {'SS d_DTW':>10}")
    for seed in range(args.seeds):
        demos = make_comanipulation(n_demos=args.n_demos, path=args.path, seed=seed)
        time_bary = GMR(phase="time", **PAPER).fit(demos).barycenter
        ss_bary = GMR(phase="arc_length", **PAPER).fit(lfd.sample_set(demos, args.delta)).barycenter
        row = [hausdorff(time_bary, demos.truth), hausdorff(ss_bary, demos.truth)]
        row += [dtw_score(time_bary, demos.truth), dtw_score(ss_bary, demos.truth)]
        rows.append(row)
        print(f"{seed:>4} {row[0]:>13.5f} {row[1]:>11.5f} {row[2]:>11.5f} {row[3]:>10.5f}")
    values = np.array(rows)
    mean, std = values.mean(axis=0), values.std(axis=0)
    print("mean +- std over seeds:")
    print(f"  TIME/GMR d_H = {mean[0]:.5f} +- {std[0]:.5f} m, d_DTW = {mean[2]:.5f} +- {std[2]:.5f}")
    print(f"  SS/GMR   d_H = {mean[1]:.5f} +- {std[1]:.5f} m, d_DTW = {mean[3]:.5f} +- {std[3]:.5f}")
    print(f"  SS/GMR closer in d_H on {int((values[:, 1] < values[:, 0]).sum())}/{len(values)} seeds")


if __name__ == "__main__":
    main()
