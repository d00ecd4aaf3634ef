"""Where a reproduction's time went, from its own records: the jobs' CPU, the main process's composing, and the
seconds of each stage summed over every group of every job, by method.

    python benchmarks/reproduction_costs.py OUT [OTHER_OUT ...]

``OUT`` is a folder written by ``scripts/reproduce.py`` (its ``wall_times.json`` and every job's ``metrics.csv`` and
``timings.csv``). The per-stage seconds are the runner's wall clock a group (``timings.csv``), which on a quiet host
is the CPU; several folders print one column each, so two runs of two versions compare side by side.

The last row is the floor of the experiments' wall time that the stages' own work sets on the run's cores, with no
cost at all outside the stages (no process, no Hydra, no file, no figure, no report): the pooled experiments'
stage seconds shared by the cores, plus those of the experiments that run alone (``scripts/reproduce.py``'s
``ALONE``) on one core.
"""

from __future__ import annotations

import argparse
import collections
import csv
import importlib.util
import json
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def _alone() -> tuple[str, ...]:
    """``scripts/reproduce.py``'s experiments that run alone, after the pool."""
    spec = importlib.util.spec_from_file_location("reproduce", ROOT / "scripts" / "reproduce.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return tuple(module.ALONE)


def costs(out: Path) -> dict[str, float]:
    """The seconds of the reproduction in ``out``: total wall, jobs' CPU, composing, and each stage by method."""
    timing = json.loads((out / "wall_times.json").read_text())
    alone = _alone()
    seconds: dict[str, float] = collections.Counter()
    pooled = by_itself = 0.0
    for metrics in sorted(out.glob("*/*/metrics.csv")):
        with metrics.open() as rows, (metrics.parent / "timings.csv").open() as times:
            for row, time in zip(csv.DictReader(rows), csv.DictReader(times), strict=True):
                stages = {name: float(time[f"seconds_{name}"] or 0.0) for name in ("align", "metrics", "resample")}
                seconds[f"align: {row.get('method') or 'none'}"] += stages["align"]
                seconds["metrics"] += stages["metrics"]
                seconds["resample"] += stages["resample"]
                if metrics.parent.parent.name in alone:
                    by_itself += sum(stages.values())
                else:
                    pooled += sum(stages.values())
    head = {"experiments, wall": timing["total"], "jobs, CPU": sum(job["cpu"] for job in timing["jobs"]),
            "composing in the main process, CPU": timing["compose_cpu"], "stages, all jobs": pooled + by_itself}
    floor = {f"floor of the experiments' wall on {timing['cores']} cores (stages only)":
             pooled / timing["cores"] + by_itself}
    return {**head, **dict(sorted(seconds.items(), key=lambda item: -item[1])), **floor}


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
