"""LeRobot export throughput: ``export_lerobot`` beside the plain lerobot loop on the same demonstrations, one run.

Usage::

    .venv/bin/python benchmarks/bench_lerobot_export.py [--n-demos 20] [--n-samples 1000]

The plain loop is what a user writes with lerobot alone: ``LeRobotDataset.create``, ``add_frame`` per frame,
``save_episode`` per episode, ``finalize``, with the same features (positions, next position as action). Both write
synthetic co-manipulation demos (about ``n_samples`` frames each, 1 kHz) to temporary folders, removed afterwards.
Prints each wall time (the lerobot import and data generation excluded), frames per second, the speed-up, whether
the two data tables are equal, and the peak resident memory of the process (``ru_maxrss``).
"""

from __future__ import annotations

import argparse
import os
import resource
import shutil
import tempfile
import time
from pathlib import Path

os.environ.setdefault("HF_HUB_OFFLINE", "1")


def plain_loop(demos, root: Path) -> None:
    """The export as lerobot's documentation writes it, frame by frame, nothing skipped."""
    import numpy as np
    from lerobot.datasets.lerobot_dataset import LeRobotDataset

    names = ["x", "y", "z"][: demos.n_dims]
    features = {"observation.state": {"dtype": "float32", "shape": (demos.n_dims,), "names": names},
                "action": {"dtype": "float32", "shape": (demos.n_dims,), "names": [f"position.{n}" for n in names]}}
    dataset = LeRobotDataset.create("bench/plain", 1000, features, root=root, use_videos=False)
    for demo in demos:
        state = demo.x.astype(np.float32)
        action = np.concatenate([state[1:], state[-1:]])
        for i in range(demo.n_samples):
            dataset.add_frame({"observation.state": state[i], "action": action[i], "task": demos.name})
        dataset.save_episode()
    dataset.finalize()


def data_table(root: Path):
    import pyarrow.parquet as pq

    return pq.read_table(sorted((root / "data").glob("*/*.parquet"))[0])


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--n-demos", type=int, default=20)
    parser.add_argument("--n-samples", type=int, default=1000)
    args = parser.parse_args()

    import lerobot.datasets.lerobot_dataset  # noqa: F401 - import cost kept out of the timing

    from lfd.datasets import make_comanipulation
    from lfd.lerobot import export_lerobot

    demos = make_comanipulation(n_demos=args.n_demos, n_samples=args.n_samples, seed=0)
    demos = demos.replace_demos(demos.demos, meta={})  # no unit: the same features as the plain loop
    frames = sum(demos.lengths)
    scratch = Path(tempfile.mkdtemp(prefix="lfd-bench-"))
    try:
        start = time.perf_counter()
        export_lerobot(demos, scratch / "lfd", fps=1000)
        lfd_seconds = time.perf_counter() - start
        start = time.perf_counter()
        plain_loop(demos, scratch / "plain")
        plain_seconds = time.perf_counter() - start
        same = data_table(scratch / "lfd").equals(data_table(scratch / "plain"))
    finally:
        shutil.rmtree(scratch)
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    print(f"demos {len(demos)}, frames {frames}, dimensions {demos.n_dims}")
    print(f"export_lerobot {lfd_seconds:8.2f} s   {frames / lfd_seconds:9.0f} frames/s")
    print(f"plain loop     {plain_seconds:8.2f} s   {frames / plain_seconds:9.0f} frames/s")
    print(f"speed-up {plain_seconds / lfd_seconds:.1f}x   data tables equal: {same}   peak RSS {peak:.0f} MiB")


if __name__ == "__main__":
    main()
