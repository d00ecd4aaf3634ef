"""Cold start: each method's first call in a fresh process against its warm call there, and ``import lfd``.

    python benchmarks/bench_cold_start.py [--repeats 3] [--out table.md] [--sweeps]

Run it after set-up (``scripts/setup.sh`` warms numba's cache of lfd's kernels: ``python -m lfd.warm``). For each
method a fresh ``python`` process imports lfd, loads LASA Angle and samples it spatially at delta 0.02 (7 demos of
about 100 points; the demos' validation is the process's first compiled call, which starts numba's runtime), builds
the aligner from ``conf/align/<name>.yaml`` as ``lfd`` does (importing its module: "build"), then times its ``fit``
twice: the first call and the warm one, CPU (``time.process_time``, all threads) and wall. "kernels compiled" counts
the signatures of lfd's kernels that the process compiled instead of loading (0 after set-up); the script runs
``python -m lfd.warm --if-needed`` first, as set-up does. SS is timed the same way on the loaded
demos. ``import lfd`` and ``lfd --help`` are timed in processes of their own. Each row is run ``--repeats`` times in
as many fresh processes; the table gives the median and, in brackets, the range. The verdict column is computed here:
first call minus warm call at most 0.3 s of CPU (issue 19), on the median.
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import statistics
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
#: (row label, overrides of ``conf/``): every method of issue 19, in the settings its runs use.
METHODS = [
    ("Euclidean", ["align=euclidean"]),
    ("DBA", ["align=dba"]),
    ("soft-DTW", ["align=softdtw"]),
    ("DTW-GI", ["align=dtwgi"]),
    ("GMR, arc length", ["align=gmr"]),
    ('GMR, phase="dtw" (the authors\' DTW/GMR)', ["align=dtw_gmr"]),
    ("DTAN, own objective, 150 epochs", ["align=dtan_variance", "align.epochs=150"]),
]
LIMIT = 0.3  # s of CPU a first call may cost over its warm call

CHILD = r"""
import json, sys, time, warnings
warnings.simplefilter("ignore")
clock = lambda: (time.process_time(), time.perf_counter())
def since(start):
    now = clock()
    return [now[0] - start[0], now[1] - start[1]]
mark = clock()
import lfd
row = {"import_lfd": since(mark)}
from lfd.datasets import load_lasa
mark = clock()
angle = load_lasa(["Angle"])[0]
row["load"] = since(mark)
method = json.loads(sys.argv[1])
if method is None:  # spatial sampling itself
    call = lambda: lfd.sample_set(angle, 0.02)
else:
    from hydra import compose, initialize_config_dir
    from lfd.cli import conf_dir
    from lfd.pipeline import instantiate
    sampled = lfd.sample_set(angle, 0.02)
    with initialize_config_dir(config_dir=str(conf_dir()), version_base="1.3"):
        config = compose("config", overrides=method)
    mark = clock()
    aligner = instantiate(config.align, key="align")
    row["build"] = since(mark)
    call = lambda: aligner.fit(sampled)
for name in ("first", "warm"):
    mark = clock()
    call()
    row[name] = since(mark)
from lfd._cache import sources_stamp
from lfd.warm import kernels
row["compiled"] = sum(sum(kernel.stats.cache_misses.values()) for kernel in kernels().values())
row["stamp"] = sources_stamp()
print(json.dumps(row))
"""


SWEEPS = r"""
import json, os, sys, time, psutil
from lfd.cli import run
out, rows = sys.argv[1], []
for index in range(2):
    sys.argv = ["lfd", "-m", "experiment=quick", "dataset.shapes=[Angle]", "align=euclidean,dba", "resample=time,ss",
                "runner.progress=false", f"hydra.sweep.dir={out}/sweep{index}"]
    start = time.perf_counter()
    code = run()
    rows.append({"code": code, "wall": time.perf_counter() - start,
                 "workers": sorted(child.pid for child in psutil.Process().children(recursive=True))})
print(json.dumps(rows))
"""


def _sweeps() -> str:
    """Two 4-job sweeps in one process (as scripts/reproduce.py runs its experiments): their workers and wall times."""
    import tempfile

    with tempfile.TemporaryDirectory() as out:
        done = subprocess.run([sys.executable, "-c", SWEEPS, out], capture_output=True, text=True, cwd=ROOT,
                              env={**os.environ, "HF_HUB_OFFLINE": "1"}, timeout=900)
    if done.returncode != 0:
        raise RuntimeError(f"bench_cold_start: sweeps: {done.stderr[-2000:]}")
    first, second = json.loads(done.stdout.strip().splitlines()[-1])
    same = "the same" if first["workers"] == second["workers"] else "**other**"
    return (f"Two 4-job sweeps in one process (`lfd.cli.run`, as `scripts/reproduce.py` runs its experiments): "
            f"{same} worker processes ran both ({first['workers']} then {second['workers']}); the first sweep took "
            f"{first['wall']:.1f} s of wall time, the second {second['wall']:.1f} s (exit codes {first['code']}, "
            f"{second['code']}).")


def _child(method: list[str] | None) -> dict:
    done = subprocess.run([sys.executable, "-c", CHILD, json.dumps(method)], capture_output=True, text=True, cwd=ROOT,
                          env={**os.environ, "HF_HUB_OFFLINE": "1"}, timeout=900)
    if done.returncode != 0:
        raise RuntimeError(f"bench_cold_start: {method}: {done.stderr[-2000:]}")
    return json.loads(done.stdout.strip().splitlines()[-1])


def _process(command: list[str]) -> tuple[float, float]:
    """CPU (user + system, the process and its children) and wall seconds of a whole command."""
    before, start = resource.getrusage(resource.RUSAGE_CHILDREN), time.perf_counter()
    subprocess.run(command, capture_output=True, check=True, cwd=ROOT)
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    return after.ru_utime + after.ru_stime - before.ru_utime - before.ru_stime, time.perf_counter() - start


def _cell(values: list[float], digits: int = 3) -> str:
    median = statistics.median(values)
    if len(values) == 1:
        return f"{median:.{digits}f}"
    return f"{median:.{digits}f} [{min(values):.{digits}f}-{max(values):.{digits}f}]"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=3, help="fresh processes per row")
    parser.add_argument("--out", help="also write the table to this file")
    parser.add_argument("--sweeps", action="store_true", help="also time two sweeps in one process (worker reuse)")
    arguments = parser.parse_args()

    warm = subprocess.run([sys.executable, "-m", "lfd.warm", "--if-needed"], cwd=ROOT, capture_output=True, text=True)
    if warm.returncode != 0:
        raise RuntimeError(f"bench_cold_start: the warm-up failed: {warm.stderr[-2000:]}")
    lines = ["| call | build [s CPU] | first call [s CPU] | warm call [s CPU] | first - warm [s CPU] | "
             "first call [s wall] | warm call [s wall] | kernels compiled | first - warm <= 0.3 s CPU |",
             "|---|---|---|---|---|---|---|---|---|"]
    imports, loads, stamps = [], [], set()
    for label, method in [("SS (`sample_set`, delta 0.02)", None), *METHODS]:
        rows = [_child(method) for _ in range(arguments.repeats)]
        imports += [row["import_lfd"] for row in rows]
        stamps |= {row["stamp"] for row in rows}
        loads += [row["load"] for row in rows]
        first, warm = [row["first"][0] for row in rows], [row["warm"][0] for row in rows]
        extra = [a - b for a, b in zip(first, warm, strict=True)]
        build = _cell([row["build"][0] for row in rows], 2) if "build" in rows[0] else "-"
        verdict = "yes" if statistics.median(extra) <= LIMIT else "**no**"
        lines.append(f"| {label} | {build} | {_cell(first)} | {_cell(warm)} | {_cell(extra)} | "
                     f"{_cell([row['first'][1] for row in rows])} | {_cell([row['warm'][1] for row in rows])} | "
                     f"{max(row['compiled'] for row in rows)} | {verdict} |")
        print(lines[-1], flush=True)
    bare = [_process([sys.executable, "-c", "pass"]) for _ in range(arguments.repeats)]
    helps = [_process([str(Path(sys.executable).parent / "lfd"), "--help"]) for _ in range(arguments.repeats)]
    cpu = [row[0] for row in imports]
    lines += [
        "",
        f"`import lfd`: {_cell(cpu)} s CPU, {_cell([row[1] for row in imports])} s wall (target <= 1.0 s CPU: "
        f"{'met' if statistics.median(cpu) <= 1.0 else '**not met**'}); loading LASA Angle after it, which validates "
        f"the demos in the process's first compiled call and so starts numba's runtime: "
        f"{_cell([row[0] for row in loads])} s CPU. `lfd --help`: {_cell([row[0] for row in helps], 2)} s CPU, "
        f"{_cell([row[1] for row in helps], 2)} s wall (a bare `python -c pass`: {_cell([row[0] for row in bare], 2)} "
        f"s CPU). {arguments.repeats} fresh processes each, median [range]; load average "
        f"{os.getloadavg()[0]:.1f} at the end.",
    ]
    if arguments.sweeps:
        lines += ["", _sweeps()]
    if len(stamps) > 1:
        lines.append("\n**lfd's kernel sources changed during the run** (the cache was rebuilt): rerun on a quiet "
                     "tree.")
    table = "\n".join(lines)
    print(table)
    if arguments.out:
        Path(arguments.out).write_text(table + "\n")


if __name__ == "__main__":
    main()
