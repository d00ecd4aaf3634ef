"""Compile every lfd kernel once, into numba's on-disk cache, so that the first run is already fast.

    python -m lfd.warm [--if-needed]   # scripts/setup.sh runs it; --if-needed: nothing when already warm

Either way it first removes the cache folders that no process has used for a day (:func:`lfd._cache.prune_stale`).

Each function of :data:`WARM_UPS` calls lfd's public functions on small data of the kinds a run gives them (LASA
Angle in 2-D, AutoLab 17 in 3-D, a synthetic pose recording; readonly float64 arrays, as :class:`lfd.Demo` holds
them), so every kernel is compiled for the signatures that runs use. A kernel compiled for another signature (another
dtype or layout) compiles again on first use, and is cached then.

**A new kernel** (a ``numba.njit(cache=True)`` function in lfd) gets warmed by a call of the public function that
uses it, added to the warm-up of its kind below (or a new function appended to :data:`WARM_UPS`).
``tests/test_cold_start.py`` runs the warm-up and fails, naming it, for any kernel of lfd that is still not compiled
(:func:`kernels` finds them all: every numba dispatcher defined in a module of lfd that has a numba decorator,
except the ``inline="always"`` helpers, which compile into their callers).
"""

from __future__ import annotations

import importlib
import sys
import time
from collections.abc import Callable

import numpy as np

__all__ = ["WARM_UPS", "kernels", "main", "uncompiled", "warm"]


def _lasa():
    from lfd.datasets import load_lasa

    return load_lasa(["Angle"])[0]


def _autolab():
    from lfd.datasets import load_autolab
    from lfd.datasets.autolab import SHIPPED_AUTOLAB_ROOT

    return load_autolab(SHIPPED_AUTOLAB_ROOT, symbols=[17])[0]


def _pose():
    from lfd.datasets import make_comanipulation

    return make_comanipulation(n_demos=3, n_samples=300, orientation="sweep", seed=0)


def sampling() -> None:
    """Demo validation, spatial sampling (one recording, a batch, the optimal step), pose SS."""
    import lfd
    from lfd.demos import Demo

    for demos, delta in ((_lasa(), 0.02), (_autolab(), 0.005)):
        demo = demos[0]
        lfd.sample_set(demos, delta)
        lfd.spatial_sampling(demo.t, demo.x, delta)
        lfd.sample_demo(demo, delta)
        lfd.optimal_delta(demo.t, demo.x, max_hausdorff=4 * delta, tolerance=1e-3, delta_start=delta / 2)
        for refused in (lambda: Demo(demo.t, np.where(np.arange(len(demo.t))[:, None] == 3, np.nan, demo.x)),
                        lambda: lfd.spatial_sampling(demo.t, demo.x, 1e6)):  # bad data; a path shorter than delta
            try:
                refused()
            except lfd.DemoError:
                pass
    poses = _pose()
    demo = poses[0]
    lfd.pose_spatial_sampling(demo.t, demo.x, demo.q, 0.01, lam=0.1)
    lfd.pose_spatial_sampling(demo.t, None, demo.q, 0.05)
    lfd.pose_spatial_sampling_batch([d.t for d in poses], [d.x for d in poses], [d.q for d in poses], 0.01, lam=0.1)
    lfd.sample_set(poses, 0.01, lam=0.1)


def online() -> None:
    """The streams (positions in 2-D and 3-D, poses) and the phase estimator along a skill."""
    from lfd.online import PhaseEstimator, PoseStream, SpatialStream

    demo = _pose()[0]
    for n_dims in (2, 3):
        positions = np.ascontiguousarray(demo.x[:, :n_dims])
        stream = SpatialStream(n_dims, 0.01)
        stream.push(demo.t, positions)
        stream.finish()
        phase = PhaseEstimator(positions[::10])
        for position in positions[:3]:
            phase.update(position)
    stream = PoseStream(3, 0.01, lam=0.1)
    stream.push(demo.t, demo.x, demo.q)
    stream.finish()


def metrics() -> None:
    """Hausdorff, DTW score and path (root and squared), the orientation metrics."""
    from lfd.metrics import angular_hausdorff, dtw_score, hausdorff, pose_dtw_score
    from lfd.metrics.dtw import dtw_path

    for demos in (_lasa(), _autolab()):
        a, b = demos[0].x[::10], demos[1].x[::10]
        hausdorff(a, b)
        dtw_score(a, b)
        dtw_score(a, b, root=True)
        dtw_path(a, b)
    poses = _pose()
    a, b = poses[0], poses[1]
    angular_hausdorff(a.q, b.q)
    pose_dtw_score(a.x, a.q, b.x, b.q, lam=0.1)
    pose_dtw_score(None, a.q, None, b.q, lam=0.1)


def aligners() -> None:
    """Every aligner that runs a kernel, and the metrics stage on its result as a run computes them (against the
    demos, the recordings and their spatial samples, the true path where known): on LASA Angle (2-D), AutoLab 17
    (3-D), synthetic data with its true path, and poses."""
    import lfd
    from lfd.align import DBA, DTAN, DTWGI, GMR, Euclidean, SoftDTW
    from lfd.datasets import make_comanipulation
    from lfd.pipeline import AlignmentMetrics, OrientationMetrics

    synthetic = make_comanipulation(n_demos=3, n_samples=300, seed=0)
    for demos, delta in ((_lasa(), 0.02), (_autolab(), 0.01), (synthetic, 0.01)):
        sampled = lfd.sample_set(demos, delta)
        measure = AlignmentMetrics(references=("recordings", "ss"), ss_delta=delta)
        for aligner in (Euclidean(), DBA(max_iter=2), SoftDTW(max_iter=2), DTWGI(max_iter=2, max_rounds=2),
                        GMR(phase="dtw", n_components=3), GMR(n_components=3), DTAN(epochs=1)):
            measure(aligner.fit(sampled), sampled)
    poses = lfd.sample_set(_pose(), 0.01, lam=0.1)
    OrientationMetrics(lam=0.1)(GMR(n_components=3).fit(poses), poses)


#: The warm-ups that :func:`warm` runs, in order.
WARM_UPS: list[Callable[[], None]] = [sampling, online, metrics, aligners]


def _kernel_modules() -> list[str]:
    """Modules of lfd that define kernels (:func:`lfd._cache.kernel_sources`: a new one is found too)."""
    from lfd._cache import PACKAGE, kernel_sources

    names = []
    for path in kernel_sources():
        parts = path.relative_to(PACKAGE.parent).with_suffix("").parts
        names.append(".".join(parts[:-1] if parts[-1] == "__init__" else parts))
    return names


def kernels() -> dict[str, object]:
    """Every numba kernel of lfd that compiles on its own: ``"module.function"`` -> its dispatcher."""
    from numba.core.registry import CPUDispatcher

    found = {}
    for name in _kernel_modules():
        module = importlib.import_module(name)
        for attribute, value in vars(module).items():
            if (isinstance(value, CPUDispatcher) and value.py_func.__module__ == name
                    and value.targetoptions.get("inline", "never") != "always"):
                found[f"{name}.{attribute}"] = value
    return found


def uncompiled() -> list[str]:
    """The kernels of :func:`kernels` that this process neither compiled nor loaded, nor called from one that it did.

    A kernel loaded from the cache brings the kernels it calls inside its own code, so those have no signature of
    their own here; they count as warm through their caller (found in the caller's global names, transitively).
    """
    found = kernels()
    by_function = {(kernel.py_func.__module__, kernel.py_func.__name__): name for name, kernel in found.items()}
    warm = [name for name, kernel in found.items() if kernel.signatures]
    reached = set(warm)
    while warm:
        caller = found[warm.pop()].py_func
        for called in caller.__code__.co_names:
            target = caller.__globals__.get(called)
            key = (getattr(getattr(target, "py_func", None), "__module__", None), getattr(target, "__name__", None))
            name = by_function.get(key)
            if name is not None and name not in reached:
                reached.add(name)
                warm.append(name)
    return [name for name in found if name not in reached]


def warm(verbose: bool = False) -> list[str]:
    """Run every warm-up of :data:`WARM_UPS`; the kernels still not compiled (they should be none).

    Raises
    ------
    Exception
        Whatever a warm-up raised (a public function whose call here is out of date): the test suite says which.
    """
    for warm_up in WARM_UPS:
        began = time.process_time()
        warm_up()
        if verbose:
            print(f"lfd.warm: {warm_up.__name__}: {time.process_time() - began:.1f} s CPU", flush=True)
    return uncompiled()


def _marker():
    """The file that says the cache holds every kernel of these sources (:func:`lfd._cache.sources_stamp`), as
    this warm-up compiles them (its own source is in the name too)."""
    import hashlib
    from pathlib import Path

    from lfd._cache import cache_folder, sources_stamp

    digest = hashlib.sha256(sources_stamp().encode() + Path(__file__).read_bytes()).hexdigest()
    return cache_folder() / f"warm-{digest[:16]}"


def main(argv: list[str] | None = None) -> int:
    """``python -m lfd.warm [--if-needed]``: remove stale cache folders, fill the cache; exit 1 when a kernel stayed
    uncompiled."""
    import argparse
    import logging
    import warnings

    from lfd._cache import CacheWarning, cache_folder, prune_stale

    parser = argparse.ArgumentParser(prog="python -m lfd.warm", description=__doc__.splitlines()[0])
    parser.add_argument("--if-needed", action="store_true",
                        help="do nothing when the cache was already warmed for these sources")
    arguments = parser.parse_args(argv)
    for folder in prune_stale():
        print(f"lfd.warm: removed {folder}, a kernel cache that no process had used for a day")
    if arguments.if_needed and _marker().is_file():
        return 0
    logging.getLogger("lfd").setLevel(logging.ERROR)  # the short warm-up fits do not converge, and need not
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)  # tslearn's h5py notice
        warnings.simplefilter("default", CacheWarning)
        left = warm(verbose=True)
    for name in left:
        print(f"lfd.warm: kernel {name} was not compiled by any warm-up (add a call to lfd/warm.py)", file=sys.stderr)
    print(f"lfd.warm: {len(kernels()) - len(left)} kernels warm; cache: {cache_folder()}")
    if left:
        return 1
    try:
        _marker().touch()
    except OSError:  # an unwritable cache: the warning above said so
        pass
    return 0


if __name__ == "__main__":
    sys.exit(main())
