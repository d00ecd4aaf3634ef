"""lfd: robot Learning from Demonstration with arc-length Spatial Sampling.

Re-parametrize demonstrations by arc length (:func:`spatial_sampling`), align them and extract the skill
(:mod:`lfd.align`), measure their agreement (:mod:`lfd.metrics`), and read or write the datasets robot-learning
people use (:mod:`lfd.datasets`).
"""

import os as _os
import sys as _sys

# the command, not a library import, nor one of its sweep's workers (multiprocessing gives them the parent's argv; they
# inherit LFD_MAIN_PID, and their parent stops them with a SIGTERM once the sweep is done)
if _os.path.basename((getattr(_sys, "argv", None) or [""])[0]) == "lfd" and "LFD_MAIN_PID" not in _os.environ:
    import lfd._command_signals  # noqa: F401 - first: a signal while lfd loads gets the command's line and code

__version__ = "0.1.0"

from lfd._cache import install_numba_cache  # before any kernel is defined: where numba caches lfd's kernels

install_numba_cache()

from lfd._lazy import lazy_exports  # noqa: E402 - after the cache set-up
from lfd.demos import Demo, DemoError, DemoSet  # noqa: E402
from lfd.sampling import (  # noqa: E402
    OptimalDelta,
    PoseSamples,
    SpatialSamples,
    optimal_delta,
    pose_spatial_sampling,
    pose_spatial_sampling_batch,
    resample_arc_length,
    resample_time,
    sample_demo,
    sample_set,
    spatial_sampling,
    spatial_sampling_batch,
)

# metrics (numba, scipy, multiSyncPy) and retime (scipy.interpolate) load on first use: ``lfd.metrics.rho``
__getattr__, __dir__, _ = lazy_exports(__name__, {}, submodules=("metrics", "retime"))

__all__ = [
    "Demo",
    "DemoError",
    "DemoSet",
    "OptimalDelta",
    "PoseSamples",
    "SpatialSamples",
    "metrics",
    "retime",
    "optimal_delta",
    "pose_spatial_sampling",
    "pose_spatial_sampling_batch",
    "resample_arc_length",
    "resample_time",
    "sample_demo",
    "sample_set",
    "spatial_sampling",
    "spatial_sampling_batch",
]
