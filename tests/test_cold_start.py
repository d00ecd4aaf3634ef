"""Start-up costs: imports on demand, numba's on-disk cache of lfd's kernels, the warm-up.

Every process here is a real ``python`` child with its own ``NUMBA_CACHE_DIR``; the read-only and the full cache
folders are real tmpfs mounts in a private mount namespace (``unshare``), since root writes through ``chmod``.
"""

from __future__ import annotations

import importlib
import json
import os
import pickle
import re
import shutil
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import numba
import numpy as np
import pytest

import lfd

ROOT = Path(__file__).resolve().parent.parent
#: What ``import lfd`` must not load (issue 19): each loads with the first function that needs it.
HEAVY = ["sklearn", "torch", "tslearn", "scipy.interpolate", "scipy.spatial", "scipy.optimize", "rosbags", "lerobot",
         "multiSyncPy", "pandas", "matplotlib", "hydra"]
WARNING = "cannot write compiled kernels"

#: A child that validates a recording (lfd.demos.first_problems, which calls _all_good: two kernels, two cache
#: writes) and prints the kernel's cache hits and misses.
VALIDATE = """
import json, numpy as np, lfd
from lfd import demos
t, x = demos.check_samples(np.arange(5.0), np.ones((5, 2)))
stats = demos.first_problems.stats
print(json.dumps({"hits": sum(stats.cache_hits.values()), "misses": sum(stats.cache_misses.values())}))
"""


def _python(code: str, cache: Path | str | None, check: bool = True, prefix: list[str] | None = None):
    """Run ``code`` in a fresh interpreter with ``NUMBA_CACHE_DIR=cache`` (None: this process's); (stdout's last line
    as JSON, stderr)."""
    environment = {**os.environ, **({} if cache is None else {"NUMBA_CACHE_DIR": str(cache)})}
    command = [*(prefix or []), sys.executable, "-c", textwrap.dedent(code)]
    done = subprocess.run(command, capture_output=True, text=True, env=environment, cwd=ROOT, timeout=300)
    if check:
        assert done.returncode == 0, done.stderr
    lines = done.stdout.strip().splitlines()
    return (json.loads(lines[-1]) if lines else None), done.stderr


def test_import_lfd_loads_no_heavy_package(tmp_path):
    loaded, _ = _python(f"""
        import json, sys, lfd
        print(json.dumps([name for name in {HEAVY!r} if name in sys.modules]))
    """, tmp_path)
    assert loaded == []


def test_a_run_of_positions_with_a_thread_limit_loads_neither_torch_nor_scipy_spatial_nor_pandas(tmp_path):
    """The thread limit without torch; the Hausdorff distances without scipy.spatial (lfd's compiled kernel), no
    rotations without orientations, the tables without pandas."""
    out = tmp_path / "run"
    loaded, _ = _python(f"""
        import json, sys
        import numpy as np
        from lfd.align import Euclidean
        from lfd.demos import DemoSet
        from lfd.pipeline import AlignmentMetrics, Pipeline, SpatialResample
        arcs = [np.column_stack([np.cos(u), np.sin(u)]) for u in (np.linspace(0, 1, 80) ** p for p in (0.7, 1.4))]
        group = DemoSet.from_arrays(arcs, name="arc")
        Pipeline(load=lambda: [group], resample=SpatialResample(0.05), align=Euclidean(),
                 metrics=[AlignmentMetrics(n_points=100)], threads=1).run({str(out)!r})
        print(json.dumps([name for name in ("torch", "scipy.spatial", "pandas") if name in sys.modules]))
    """, None)
    assert "hausdorff" in (out / "metrics.csv").read_text().splitlines()[0].split(",")
    assert loaded == []


def test_the_bars_of_a_run_and_of_dtan_create_no_multiprocessing_lock(tmp_path):
    """tqdm's default lock makes a multiprocessing lock with a process's first bar: a named semaphore in a sweep's
    worker, which leaked when the worker ended (the resource tracker's warning). lfd's bars, shown or not, use none."""
    out = tmp_path / "run"
    made, _ = _python(f"""
        import json
        import numpy as np
        import tqdm.std
        from lfd.align.dtan import DTAN
        from lfd.demos import DemoSet
        from lfd.pipeline import Pipeline, SpatialResample
        arcs = [np.column_stack([np.cos(u), np.sin(u)]) for u in (np.linspace(0, 1, 80) ** p for p in (0.7, 1.4))]
        group = DemoSet.from_arrays(arcs, name="arc")
        Pipeline(load=lambda: [group], resample=SpatialResample(0.05), align=DTAN(epochs=2, n_points=60),
                 progress=True).run({str(out)!r})
        print(json.dumps(hasattr(tqdm.std.TqdmDefaultWriteLock, "mp_lock")))
    """, None)
    assert (out / "metrics.csv").is_file()
    assert made is False


@pytest.mark.parametrize("package", ["lfd", "lfd.align", "lfd.align.dtan", "lfd.datasets", "lfd.lerobot", "lfd.metrics",
                                     "lfd.pipeline", "lfd.report", "lfd.sampling"])
def test_every_exported_name_is_the_one_its_module_defines(package):
    module = importlib.import_module(package)
    for name in module.__all__:
        value = getattr(module, name)
        if hasattr(value, "__module__") and not isinstance(value, type(lfd)) and value.__module__.startswith("lfd"):
            assert getattr(importlib.import_module(value.__module__), value.__name__) is value, f"{package}.{name}"
        assert name in dir(module)
    with pytest.raises(AttributeError, match="no attribute 'nonexistent'"):
        module.nonexistent  # noqa: B018


def test_a_function_named_as_its_module_stays_the_function():
    importlib.import_module("lfd.metrics.synchrony")  # the import system binds the module on the package: not over it
    from lfd.metrics import synchrony
    from lfd.pipeline import instantiate

    assert callable(synchrony) and synchrony.__module__ == "lfd.metrics.synchrony"
    assert callable(instantiate) and instantiate.__module__ == "lfd.pipeline.instantiate"


def _index_files(cache: Path) -> list[Path]:
    return sorted(cache.rglob("*.nbi"))


def test_cache_lives_in_a_folder_per_lfd_and_numba_version(tmp_path):
    from importlib.metadata import version

    cache = tmp_path / "missing" / "cache"  # created on first use
    stats, _ = _python(VALIDATE, cache)
    assert stats == {"hits": 0, "misses": 1}
    (folder,) = cache.iterdir()
    assert re.fullmatch(rf"lfd-{re.escape(version('lfd'))}-numba-{re.escape(numba.__version__)}-[0-9a-f]{{16}}",
                        folder.name), folder.name
    assert {path.name.split("-")[0] for path in _index_files(folder)} == {"demos._all_good", "demos.first_problems"}
    assert _python(VALIDATE, cache)[0] == {"hits": 1, "misses": 0}
    # another lfd version reads another folder (the name above); an index that another numba wrote is never read
    # (its first pickle is numba's version)
    for index in _index_files(folder):
        with open(index, "rb") as handle:
            assert pickle.load(handle) == numba.__version__
            rest = handle.read()
        index.write_bytes(pickle.dumps("0.0.0") + rest)
    assert _python(VALIDATE, cache)[0] == {"hits": 0, "misses": 1}


def _checkout(tmp_path) -> Path:
    """A second checkout of lfd whose kernel sources differ from this one's by a comment in lfd/demos.py."""
    other = tmp_path / "other-checkout"
    shutil.copytree(ROOT / "lfd", other / "lfd", ignore=shutil.ignore_patterns("__pycache__"))
    with open(other / "lfd" / "demos.py", "a") as handle:
        handle.write("\n# another checkout's edit\n")
    return other


def _python_in(checkout: Path, code: str, cache: Path):
    """Run ``code`` with the lfd of ``checkout`` (first on the path, and the working folder); stdout's last line as
    JSON."""
    environment = {**os.environ, "NUMBA_CACHE_DIR": str(cache), "PYTHONPATH": str(checkout)}
    done = subprocess.run([sys.executable, "-c", textwrap.dedent(code)], capture_output=True, text=True,
                          env=environment, cwd=checkout, timeout=300)
    assert done.returncode == 0, done.stderr
    return json.loads(done.stdout.strip().splitlines()[-1])


#: :data:`VALIDATE` that also prints which lfd ran and its cache folder.
VALIDATE_WHERE = VALIDATE.replace("print(json.dumps({", """from lfd._cache import cache_folder
print(json.dumps({"lfd": lfd.__file__, "folder": str(cache_folder()), """)
#: A child that prints which lfd it imports and its cache folder (importing lfd marks that folder used).
WHERE = """
import json, lfd
from lfd._cache import cache_folder
print(json.dumps({"lfd": lfd.__file__, "folder": str(cache_folder())}))
"""


def test_checkouts_with_other_kernel_sources_keep_their_own_folders(tmp_path):
    """Two checkouts of one lfd version whose kernel sources differ, used in turn on one cache root: each compiles
    once into its own folder, and neither's later runs compile again (in one shared folder each would have replaced
    the other's entries, and each run would compile); a third copy of this checkout's sources uses its entries."""
    cache, other = tmp_path / "cache", _checkout(tmp_path)
    runs = [_python_in(checkout, VALIDATE_WHERE, cache) for checkout in (ROOT, other, ROOT, other)]
    assert [Path(run["lfd"]).parent for run in runs] == [ROOT / "lfd", other / "lfd"] * 2
    assert [{"hits": run["hits"], "misses": run["misses"]} for run in runs] == (
        [{"hits": 0, "misses": 1}] * 2 + [{"hits": 1, "misses": 0}] * 2)
    here, there = runs[0]["folder"], runs[1]["folder"]
    assert here != there and [run["folder"] for run in runs] == [here, there] * 2
    assert sorted(path.name for path in cache.iterdir()) == sorted([Path(here).name, Path(there).name])
    clone = tmp_path / "clone"  # the same sources in a third place: a fresh clone of this commit
    shutil.copytree(ROOT / "lfd", clone / "lfd", ignore=shutil.ignore_patterns("__pycache__"))
    run = _python_in(clone, VALIDATE_WHERE, cache)
    assert Path(run["lfd"]).parent == clone / "lfd" and run["folder"] == here and run["hits"] == 1


#: A process of the other checkout that imports lfd (which marks its cache folder used) and stays alive until a file
#: appears, then says whether its folder's entry is still there.
WAITING = """
import json, os, time, lfd
from lfd._cache import cache_folder
open(READY, "w").close()
while not os.path.exists(GO):
    time.sleep(0.01)
print(json.dumps((cache_folder() / "lfd" / "entry.nbi").read_text()))
"""


def _age(folder: Path, seconds: float) -> None:
    """Make a folder and its sub-folders look unused for ``seconds``."""
    then = time.time() - seconds
    for path in (folder, *[path for path in folder.rglob("*") if path.is_dir()]):
        os.utime(path, (then, then))


def test_stale_cache_folders_are_pruned_and_one_in_use_is_kept(tmp_path):
    """``python -m lfd.warm``'s pruning (lfd._cache.prune_stale, run in real processes): of lfd's folders in the
    root, it removes those unused for a day, never this checkout's, never one that a running process of another
    checkout has marked used, never anything in the root that is not of lfd's naming."""
    from lfd._cache import STALE_AFTER

    cache, other = tmp_path / "cache", _checkout(tmp_path)
    mine, theirs = (Path(_python_in(checkout, WHERE, cache)["folder"]) for checkout in (ROOT, other))
    old_version = cache / "lfd-0.0.1-numba-0.50.0"  # written before the folders were stamped
    foreign = cache / "tslearn_0123abcd"  # numba's cache of another package under NUMBA_CACHE_DIR
    for folder in (mine, theirs, old_version, foreign):
        (folder / "lfd").mkdir(parents=True)
        (folder / "lfd" / "entry.nbi").write_text(folder.name)
        _age(folder, 2 * STALE_AFTER)
    interrupted = cache / ".lfd-removing-1-0a"  # a removal that was killed half-way
    (interrupted / "lfd").mkdir(parents=True)

    ready, go = tmp_path / "ready", tmp_path / "go"
    code = WAITING.replace("READY", repr(str(ready))).replace("GO", repr(str(go)))
    environment = {**os.environ, "NUMBA_CACHE_DIR": str(cache), "PYTHONPATH": str(other)}
    running = subprocess.Popen([sys.executable, "-c", code], cwd=other, env=environment, stdout=subprocess.PIPE,
                               stderr=subprocess.PIPE, text=True)
    try:
        deadline = time.time() + 120
        while not ready.exists() and running.poll() is None and time.time() < deadline:
            time.sleep(0.05)
        assert ready.exists(), running.communicate()[1] if running.poll() is not None else "no start in 120 s"
        prune = """
            import json
            from lfd._cache import prune_stale
            print(json.dumps([path.name for path in prune_stale()]))
        """
        assert _python_in(ROOT, prune, cache) == [old_version.name]
        assert sorted(path.name for path in cache.iterdir()) == sorted([mine.name, theirs.name, foreign.name])
        go.touch()
        out, err = running.communicate(timeout=120)
        assert running.returncode == 0, err
        assert json.loads(out.strip().splitlines()[-1]) == theirs.name
    finally:
        running.kill()
        running.wait()
    # a day later, no process of the other checkout has run: its folder goes; this checkout's stays, used or not
    later = prune.replace("prune_stale()", f"prune_stale(now={time.time() + 2 * STALE_AFTER!r})")
    assert _python_in(ROOT, later, cache) == [theirs.name]
    assert sorted(path.name for path in cache.iterdir()) == sorted([mine.name, foreign.name])


def test_stamp_covers_every_file_that_defines_a_kernel(tmp_path):
    from lfd._cache import KERNEL_LINE, PACKAGE, kernel_sources

    sources = {path.relative_to(PACKAGE).as_posix() for path in kernel_sources()}
    assert {"demos.py", "sampling/spatial.py", "sampling/pose.py", "sampling/_kernel.py", "metrics/_kernel.py",
            "align/_grid.py"} <= sources
    for path in PACKAGE.rglob("*.py"):
        text = path.read_text()
        decorated = any(line.lstrip().startswith(("@numba.njit", "@numba.jit", "@njit", "@intrinsic"))
                        for line in text.splitlines())
        assert decorated == (path.relative_to(PACKAGE).as_posix() in sources), path
    assert KERNEL_LINE.search(b"    @numba.njit(cache=True)\n") and not KERNEL_LINE.search(b"x = numba.njit\n")


def _unwritable_case(tmp_path, mount: str | None):
    """Validate with an unusable cache folder: (the kernel's cache stats, stderr)."""
    if mount is None:
        blocker = tmp_path / "a-file"
        blocker.write_text("not a folder")
        cache, prefix = blocker / "cache", None  # neither exists nor can be created
    else:
        if shutil.which("unshare") is None:
            pytest.skip("unshare (util-linux) is needed for a private tmpfs mount")
        cache = tmp_path / "mount"
        cache.mkdir()
        probe = subprocess.run(["unshare", "-rm", "mount", "-t", "tmpfs", "-o", mount, "tmpfs", str(cache)],
                               capture_output=True, text=True)
        if probe.returncode != 0:
            pytest.skip(f"no private tmpfs mount here: {probe.stderr.strip()}")
        script = f'mount -t tmpfs -o {mount} tmpfs "{cache}" && exec "$@"'
        prefix = ["unshare", "-rm", "sh", "-c", script, "sh"]
    return _python(VALIDATE, cache, prefix=prefix)


@pytest.mark.parametrize("mount", [None, "ro,size=64k", "size=4k"], ids=["cannot-create", "read-only", "full"])
def test_an_unwritable_cache_folder_compiles_in_memory_with_one_warning(tmp_path, mount):
    stats, stderr = _unwritable_case(tmp_path, mount)
    assert stats == {"hits": 0, "misses": 1}  # compiled, and the run went on
    assert stderr.count(WARNING) == 1 and "CacheWarning" in stderr, stderr  # two kernels failed to save: one warning


#: Two children compile different signatures of one kernel at the same moment into one empty cache (each waits for a
#: start file), then print what the kernel returned for each input.
RACE = """
import json, os, sys, time
import numpy as np
import lfd
from lfd.align._grid import _uniform_rows

inputs = {inputs}
while not os.path.exists({start!r}):
    time.sleep(0.001)
answers = {{name: bool(_uniform_rows(make())) for name, make in inputs.items()}}
stats = _uniform_rows.stats
print(json.dumps({{"answers": answers, "hits": sum(stats.cache_hits.values()),
                  "misses": sum(stats.cache_misses.values())}}))
"""
UNIFORM = "np.linspace(0, 1, 9)[None, :]"
INPUTS_A = {"f8": f"lambda: np.ascontiguousarray({UNIFORM}, dtype=np.float64)",
            "i8": "lambda: np.array([[0, 1, 2, 3]], dtype=np.int64)"}
INPUTS_B = {"f4": f"lambda: np.ascontiguousarray({UNIFORM}, dtype=np.float32)",
            "i4": "lambda: np.array([[0, 1, 3, 4]], dtype=np.int32)"}


def _inputs(table: dict) -> str:
    return "{" + ", ".join(f"{name!r}: {make}" for name, make in table.items()) + "}"


def test_two_processes_writing_the_cache_at_once_leave_it_whole(tmp_path):
    cache, start = tmp_path / "cache", tmp_path / "start"
    environment = {**os.environ, "NUMBA_CACHE_DIR": str(cache)}
    children = [subprocess.Popen([sys.executable, "-c", RACE.format(inputs=_inputs(table), start=str(start))],
                                 stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=environment, cwd=ROOT)
                for table in (INPUTS_A, INPUTS_B)]
    time.sleep(3.0)  # both children have imported lfd and wait
    start.touch()
    results = {}
    for child in children:
        out, err = child.communicate(timeout=300)
        assert child.returncode == 0, err
        results.update(json.loads(out.strip().splitlines()[-1])["answers"])
    # oracle: numpy's own check of each row's uniformity
    expected = {}
    for name, make in {**INPUTS_A, **INPUTS_B}.items():
        values = np.asarray(eval(make)(), dtype=float)  # noqa: S307 - the tables above
        expected[name] = bool(np.allclose(values, np.linspace(values[:, 0], values[:, -1], values.shape[1], axis=1),
                                          rtol=0, atol=1e-12))
    assert results == expected and not all(expected.values())

    # a third process loads all four signatures from the cache (none compiled) and gives the same answers
    third, _ = _python(RACE.format(inputs=_inputs({**INPUTS_A, **INPUTS_B}), start=str(start)), cache)
    assert third == {"answers": expected, "hits": 4, "misses": 0}


def test_warm_up_compiles_every_kernel_with_the_signatures_runs_use():
    """``python -m lfd.warm --if-needed`` (set-up) succeeds only when the warm-up left no kernel of lfd cold (it says
    so by a marker named for these sources and this warm-up); then a fresh process runs the common paths and
    compiles nothing: each kernel loads from the cache (the suite's own)."""
    warmed = subprocess.run([sys.executable, "-m", "lfd.warm", "--if-needed"], capture_output=True, text=True,
                            cwd=ROOT, timeout=600)
    assert warmed.returncode == 0, warmed.stderr
    run, _ = _python("""
        import json, lfd, lfd.warm
        from lfd.align import DBA, GMR
        from lfd.datasets import load_lasa
        from lfd.pipeline import AlignmentMetrics

        sampled = lfd.sample_set(load_lasa(["Angle"])[0], 0.02)
        for aligner in (DBA(max_iter=2), GMR(phase="dtw", n_components=3)):
            AlignmentMetrics()(aligner.fit(sampled), sampled)
        kernels = lfd.warm.kernels()
        print(json.dumps({"kernels": len(kernels), "compiled": sorted(
            name for name, kernel in kernels.items() if sum(kernel.stats.cache_misses.values()))}))
    """, None)
    assert run["kernels"] >= 30 and run["compiled"] == []


def test_sweeps_run_in_one_process_share_their_workers(tmp_path):
    """``lfd.cli.run`` (scripts/reproduce.py's way) returns each sweep's exit code, and the launcher's worker processes
    of the first sweep run the second one too."""
    rows, _ = _python(f"""
        import json, sys, psutil
        from lfd.cli import run
        rows = []
        for index in range(2):
            sys.argv = ["lfd", "-m", "dataset.shapes=[Angle]", "align=euclidean", "resample=time,ss",
                        "runner.progress=false", "runner.threads=1", "hydra.sweep.dir={tmp_path}/sweep" + str(index)]
            code = run()
            rows.append({{"code": code, "workers": sorted(p.pid for p in psutil.Process().children(recursive=True))}})
        print(json.dumps(rows))
    """, None)
    assert [row["code"] for row in rows] == [0, 0]
    assert rows[0]["workers"] and rows[1]["workers"] == rows[0]["workers"]
    for index in range(2):
        assert sorted(path.name for path in (tmp_path / f"sweep{index}").iterdir() if path.is_dir()) == ["0", "1"]
