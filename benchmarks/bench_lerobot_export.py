"""Time and peak memory of a LeRobot export: 1,000 synthetic demonstrations of about 2,000 samples (2 M frames).

Usage::

    .venv/bin/python benchmarks/bench_lerobot_export.py [--n-demos 1000] [--n-samples 2000] [--target DIR]

Prints the wall time of the export alone (data generation and the lerobot import excluded), frames per second,
the peak resident memory of the process (``ru_maxrss``) and the dataset's size on disk.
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


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--n-demos", type=int, default=1000)
    parser.add_argument("--n-samples", type=int, default=2000)
    parser.add_argument("--target", help="where to write (default: a temporary folder, removed afterwards)")
    args = parser.parse_args()

    import lerobot.datasets.lerobot_dataset  # noqa: F401 - import cost kept out of the timing

    from lfd.datasets import export_lerobot, make_comanipulation

    demos = make_comanipulation(n_demos=args.n_demos, n_samples=args.n_samples, seed=0)
    frames = sum(demos.lengths)
    scratch = None if args.target else Path(tempfile.mkdtemp(prefix="lfd-bench-"))
    target = Path(args.target) if args.target else scratch / "dataset"
    before = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    start = time.perf_counter()
    export_lerobot(demos, target, overwrite=True)
    elapsed = time.perf_counter() - start
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    size = sum(path.stat().st_size for path in target.rglob("*") if path.is_file()) / 2**20
    print(f"demos {len(demos)}, frames {frames}, dimensions {demos.n_dims}")
    print(f"export  {elapsed:8.1f} s   {frames / elapsed:10.0f} frames/s   {1e3 * elapsed / len(demos):7.1f} ms/demo")
    print(f"peak RSS {peak:7.0f} MiB (before the export: {before:.0f} MiB)   on disk {size:.1f} MiB")
    if scratch is not None:
        shutil.rmtree(scratch)


if __name__ == "__main__":
    main()
