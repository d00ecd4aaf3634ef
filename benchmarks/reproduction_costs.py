"""Where a reproduction's time went, from its own records: the jobs' CPU, the main process's composing, and the
seconds of each stage summed over every group of every job, by method.

    python benchmarks/reproduction_costs.py OUT [OTHER_OUT ...]

``OUT`` is a folder written by ``scripts/reproduce.py`` (its ``wall_times.json`` and every job's ``metrics.csv`` and
``timings.csv``). The per-stage seconds are the runner's wall clock a group (``timings.csv``), which on a quiet host
is the CPU; several folders print one column each, so two runs of two versions compare side by side.
"""

from __future__ import annotations

import argparse
import collections
import csv
import json
from pathlib import Path


def costs(out: Path) -> dict[str, float]:
    """The seconds of the reproduction in ``out``: total wall, jobs' CPU, composing, and each stage by method."""
    timing = json.loads((out / "wall_times.json").read_text())
    seconds: dict[str, float] = collections.Counter()
    for metrics in sorted(out.glob("*/*/metrics.csv")):
        with metrics.open() as rows, (metrics.parent / "timings.csv").open() as times:
            for row, time in zip(csv.DictReader(rows), csv.DictReader(times), strict=True):
                seconds[f"align: {row.get('method') or 'none'}"] += float(time["seconds_align"] or 0.0)
                seconds["metrics"] += float(time["seconds_metrics"] or 0.0)
                seconds["resample"] += float(time["seconds_resample"] or 0.0)
    head = {"experiments, wall": timing["total"], "jobs, CPU": sum(job["cpu"] for job in timing["jobs"]),
            "composing in the main process, CPU": timing["compose_cpu"]}
    return {**head, **dict(sorted(seconds.items(), key=lambda item: -item[1]))}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("out", nargs="+", type=Path, help="folders written by scripts/reproduce.py")
    folders = parser.parse_args().out
    columns = [costs(out) for out in folders]
    names = list(dict.fromkeys(name for column in columns for name in column))
    print("| seconds | " + " | ".join(str(out) for out in folders) + " |")
    print("|---|" + "---|" * len(columns))
    for name in names:
        print(f"| {name} | " + " | ".join(f"{column.get(name, 0.0):.1f}" for column in columns) + " |")


if __name__ == "__main__":
    main()
