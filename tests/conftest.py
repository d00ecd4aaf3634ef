"""Shared fixtures: AutoLab symbol 17 (the copy shipped in lfd), offline Hugging Face, a non-interactive matplotlib,
and an on-disk cache for the compiled functions of tslearn, the oracle of the DTW-family tests."""

from __future__ import annotations

import hashlib
import os
import pickle
import sys
import types
from pathlib import Path

os.environ.setdefault("HF_HUB_OFFLINE", "1")
os.environ.setdefault("MPLBACKEND", "Agg")
os.environ.setdefault("LFD_REPORT_STRICT", "1")  # a report section that raises fails the tests (lfd.report.markdown)
# One BLAS / OpenMP thread in each worker and in every process a test starts (before numpy loads here; the children
# inherit it): the two workers already keep both cores busy, and a second OpenBLAS thread on the small products of
# the tests only waits for the first, spinning. In alternating runs of the suite (benchmarks/suite_costs.py), 150-174 s
# and 278-324 s of CPU with it against 167-201 s and 305-364 s without (README, Testing).
for _name in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_name, "1")

import numpy as np  # noqa: E402
import pytest  # noqa: E402
from hypothesis import settings  # noqa: E402

# The suite's property tests are derandomized: the same examples on every machine, so a counterexample stored in one
# machine's database cannot turn CI red. The randomized search is a separate run:
# `HYPOTHESIS_PROFILE=explore bash scripts/test.sh` (README, Testing).
settings.register_profile("ci", derandomize=True, database=None, print_blob=True)
settings.register_profile("explore", derandomize=False, max_examples=500)
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "ci"))


#: Test files whose tests wait on real ``lfd`` processes, a notebook kernel or a policy's training, about the longest
#: first. They run first (each file whole, so its module fixtures are built once a worker), and the two xdist workers
#: end on short tests, not one waiting on the other's last long one. A file not named keeps its place after them.
SLOW_FILES = [
    "test_reliability_cli.py", "test_exit_codes.py", "test_lerobot.py", "test_notebook.py",
    "test_online_environment.py", "test_pipeline_sweep.py", "test_cold_start.py", "test_resume_refusals.py",
    "test_pipeline.py", "test_reliability_ray.py", "test_conf.py", "test_sections_render.py", "test_rosbag.py",
    "test_readme.py", "test_dtan.py", "test_reproduce_script.py",
]


def pytest_collection_modifyitems(items):
    rank = {name: index for index, name in enumerate(SLOW_FILES)}
    items.sort(key=lambda item: rank.get(item.path.name, len(SLOW_FILES)))  # stable: the order within a file stays


@pytest.fixture(scope="session")
def autolab_root() -> Path:
    """The folder holding ``Panda_CoManipulation_Data/17/symbol_data.mat``: the copy shipped inside lfd."""
    from lfd.datasets.autolab import SHIPPED_AUTOLAB_ROOT

    if not (SHIPPED_AUTOLAB_ROOT / "Panda_CoManipulation_Data/17/symbol_data.mat").is_file():
        pytest.fail(f"AutoLab symbol 17 not found at {SHIPPED_AUTOLAB_ROOT}: it ships with lfd (lfd/datasets/data/autolab)")
    return SHIPPED_AUTOLAB_ROOT


@pytest.fixture(scope="session")
def autolab_recordings(autolab_root) -> list[np.ndarray]:
    """The six position recordings of symbol 17, each (T_i, 3) in metres."""
    from scipy.io import loadmat

    data = loadmat(autolab_root / "Panda_CoManipulation_Data/17/symbol_data.mat")["symbol_data"]
    return [np.asarray(data[0, i]["pos"], dtype=float).T for i in range(data.shape[1])]


# tslearn's numba functions (dtw_path, soft-DTW, DBA's steps: the oracles that lfd's own kernels are tested against)
# have no on-disk cache, so each test worker compiled them again, some 15-20 s of CPU (issue 19). Here each one gets
# numba's own cache (Dispatcher.enable_caching, the cache=True machinery; numba's folder for tslearn's files, or
# NUMBA_CACHE_DIR), with lfd's write discipline (lfd._cache: a lock on the folder, the code before its index entry)
# so that two workers compiling at once cannot corrupt it. The oracles run the same compiled code, loaded instead of
# compiled. tslearn builds some of them as closures over other compiled functions (``__make_dtw(backend)``); numba's
# index key pickles a closure's cells, and a pickled dispatcher differs in every process, so those would never hit:
# their key names each captured function by module, name and bytecode instead.
_tslearn_modules = 0


def _describe(value, depth: int = 0):
    """A closure cell as a stable, picklable key: a compiled function by name and bytecode (and its own cells)."""
    from numba.core.dispatcher import Dispatcher

    if isinstance(value, Dispatcher) and depth < 4:
        function = value.py_func
        cells = tuple(_describe(cell.cell_contents, depth + 1) for cell in function.__closure__ or ())
        return ("dispatcher", function.__module__, function.__qualname__,
                hashlib.sha256(function.__code__.co_code).hexdigest(), cells)
    if isinstance(value, types.ModuleType):
        return ("module", value.__name__)
    pickle.dumps(value)  # anything else must pickle the same way in every process (raises otherwise)
    return value


def _closure_key(function):
    """numba's ``Cache._index_key`` for a closure, with :func:`_describe` for its cells; None: keep numba's."""
    try:
        cells = pickle.dumps(tuple(_describe(cell.cell_contents) for cell in function.__closure__))
    except Exception:  # noqa: BLE001 - a cell that does not pickle stably: numba's key (a miss each process)
        return None
    code = hashlib.sha256(function.__code__.co_code).hexdigest()

    def key(sig, codegen):
        return sig, codegen.magic_tuple(), (code, hashlib.sha256(cells).hexdigest())

    return key


def _cache_tslearn_functions() -> None:
    """Give every compiled function of the tslearn modules loaded so far an on-disk cache (see above)."""
    global _tslearn_modules
    loaded = [module for name, module in list(sys.modules.items()) if name.split(".")[0] == "tslearn" and module]
    if len(loaded) == _tslearn_modules:
        return
    _tslearn_modules = len(loaded)
    from numba.core.caching import NullCache
    from numba.core.registry import CPUDispatcher

    from lfd._cache import ordered_index_file, write_lock

    for module in loaded:
        for value in list(vars(module).values()):
            if not (isinstance(value, CPUDispatcher) and value.py_func.__module__.startswith("tslearn")
                    and isinstance(value._cache, NullCache)):
                continue
            try:
                value.enable_caching()
            except RuntimeError:  # numba finds no writable folder for it: it compiles in memory, as before
                continue
            cache = value._cache
            cache._cache_file = ordered_index_file()(cache._cache_path, cache._impl.filename_base,
                                                     cache._impl.locator.get_source_stamp())
            if value.py_func.__closure__:
                key = _closure_key(value.py_func)
                if key is not None:
                    cache._index_key = key
            save = cache.save_overload

            def locked_save(sig, data, save=save, folder=cache._cache_path):
                try:
                    with write_lock(folder):
                        save(sig, data)
                except OSError:  # a folder that became unwritable: this compile stays in memory
                    pass

            cache.save_overload = locked_save


def pytest_runtest_setup(item):
    _cache_tslearn_functions()  # a test module may import tslearn late: new modules are served before each test
