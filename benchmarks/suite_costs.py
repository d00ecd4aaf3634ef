"""Where the test suite's time goes: its wall time, the CPU of the tests themselves against that of the processes
they start, and the floor those set on the machine's cores.

    python benchmarks/suite_costs.py [PYTEST_ARGS ...]

Runs ``pytest -q -n 2`` (the README's test command) with this module as a plugin in every worker: each test's wall
time, its own CPU and the CPU of the child processes it waited for (``RUSAGE_CHILDREN``: an ``lfd`` process with
its launcher's workers, a notebook's kernel). A ``sitecustomize`` on ``PYTHONPATH`` counts the Python processes
started under the suite (those whose environment keeps ``PYTHONPATH``: a lower bound). The CPU of the whole run is
the pytest process's children's after it ends.

The floors: the whole run's CPU shared by the cores, and the same without the child processes (the suite's wall time
if every process a test starts cost nothing). Then the 15 costliest test files and the 30 costliest tests.
``LFD_SUITE_COSTS_OUT=FILE`` also writes every test's record (its worker, start, wall and CPU) to ``FILE``, one JSON
object a line: the workers' timelines (when each started its first test, when it ended its last).
"""

from __future__ import annotations

import collections
import json
import os
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
RECORDS = "LFD_SUITE_COSTS"  # the folder of the records, set for the workers

SITECUSTOMIZE = """
import os
with open(os.path.join({folder!r}, "processes.txt"), "a") as processes:
    processes.write(f"{{os.getpid()}}\\n")
"""


def _cpu(usage) -> float:
    return usage.ru_utime + usage.ru_stime


if os.environ.get(RECORDS):  # loaded by pytest (-p suite_costs): one record a test
    import pytest

    _OUT = None

    @pytest.hookimpl(hookwrapper=True)
    def pytest_runtest_protocol(item, nextitem):
        global _OUT
        if _OUT is None:
            _OUT = open(Path(os.environ[RECORDS]) / f"tests-{os.getpid()}.jsonl", "a")  # noqa: SIM115
        own, children, wall = (_cpu(resource.getrusage(resource.RUSAGE_SELF)),
                               _cpu(resource.getrusage(resource.RUSAGE_CHILDREN)), time.perf_counter())
        yield
        _OUT.write(json.dumps({
            "test": item.nodeid, "worker": os.environ.get("PYTEST_XDIST_WORKER"), "start": wall,
            "wall": time.perf_counter() - wall,
            "own": _cpu(resource.getrusage(resource.RUSAGE_SELF)) - own,
            "children": _cpu(resource.getrusage(resource.RUSAGE_CHILDREN)) - children,
        }) + "\n")
        _OUT.flush()


def main() -> None:
    with tempfile.TemporaryDirectory(prefix="lfd-suite-costs-") as folder:
        hook = Path(folder) / "hook"
        hook.mkdir()
        (hook / "sitecustomize.py").write_text(SITECUSTOMIZE.format(folder=folder))
        path = os.pathsep.join(filter(None, [str(hook), str(Path(__file__).parent), os.environ.get("PYTHONPATH")]))
        environment = {**os.environ, "PYTHONPATH": path, RECORDS: folder, "HF_HUB_OFFLINE": "1", "MPLBACKEND": "Agg"}
        start = time.perf_counter()
        done = subprocess.run([sys.executable, "-m", "pytest", "-q", "-n", "2", "-p", "suite_costs",
                               "-p", "no:cacheprovider", *sys.argv[1:]], cwd=ROOT, env=environment)
        wall = time.perf_counter() - start
        total = _cpu(resource.getrusage(resource.RUSAGE_CHILDREN))
        records = [json.loads(line) for file in Path(folder).glob("tests-*.jsonl") for line in file.open()]
        processes = len((Path(folder) / "processes.txt").read_text().split())
    if os.environ.get("LFD_SUITE_COSTS_OUT"):  # every test's record, for a closer look
        Path(os.environ["LFD_SUITE_COSTS_OUT"]).write_text("".join(json.dumps(record) + "\n" for record in records))
    own = sum(record["own"] for record in records)
    children = sum(record["children"] for record in records)
    cores = os.cpu_count() or 1
    print(f"\npytest exit code {done.returncode}; {len(records)} tests; load average {os.getloadavg()[0]:.1f}")
    print("| seconds | |\n|---|---|")
    for name, value in [("wall", wall), ("CPU, the whole run", total), ("CPU, the tests themselves", own),
                        ("CPU, the processes the tests started", children),
                        ("CPU, outside the tests (start-up, collection)", total - own - children),
                        (f"floor on {cores} cores: the whole run's CPU", total / cores),
                        (f"floor on {cores} cores without the tests' processes", (total - children) / cores)]:
        print(f"| {name} | {value:.0f} |")
    print(f"\n{processes} Python processes started under the suite (at least; the 2 workers and pytest included)")
    files: dict[str, list[float]] = collections.defaultdict(lambda: [0.0, 0.0, 0.0, 0])
    for record in records:
        row = files[record["test"].split("::")[0]]
        row[0] += record["wall"]
        row[1] += record["own"]
        row[2] += record["children"]
        row[3] += 1
    print("\n| test file | tests | wall [s] | own CPU [s] | processes' CPU [s] |\n|---|---|---|---|---|")
    for name, (test_wall, test_own, test_children, count) in sorted(files.items(), key=lambda item: -item[1][1]
                                                                     - item[1][2])[:15]:
        print(f"| {name} | {count} | {test_wall:.0f} | {test_own:.0f} | {test_children:.0f} |")
    print("\n| test | wall [s] | own CPU [s] | processes' CPU [s] |\n|---|---|---|---|")
    for record in sorted(records, key=lambda record: -record["own"] - record["children"])[:30]:
        print(f"| {record['test']} | {record['wall']:.1f} | {record['own']:.1f} | {record['children']:.1f} |")
    sys.exit(done.returncode)


if __name__ == "__main__":
    main()
