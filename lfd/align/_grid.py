"""Shared plumbing of the aligners: the demos' parameter, a common grid, and warping along a DTW path.

A demonstration is parametrized by normalized arc length when it carries ``s`` (after spatial sampling) and by
normalized time otherwise, so every method works the same in both domains. Methods that need equal lengths resample
each demo on its own normalized parameter to a common number of points (:func:`common_grid`).
"""

from __future__ import annotations

import numba
import numpy as np

from lfd.demos import Demo, DemoError, DemoSet
from lfd.sampling import arc_length, resample_arc_length, resample_time

__all__ = ["PARAMETERS", "common_grid", "domain", "normalized_parameter", "warp_onto"]

#: The parameters a demo can be read on: ``"auto"`` is arc length when every demo carries ``s``, else time.
PARAMETERS = ("auto", "time", "arc_length")


def domain(demos: DemoSet, parameter: str = "auto") -> str:
    """Resolve ``parameter`` for a set: ``"time"`` or ``"arc_length"``.

    ``"auto"`` gives arc length when every demo carries ``s`` and time when none does; a set that mixes both is an
    error naming the first demo that differs.
    """
    if parameter not in PARAMETERS:
        raise ValueError(f"parameter must be one of {PARAMETERS}, got {parameter!r}")
    if parameter != "auto":
        return parameter
    has_s = [demo.s is not None for demo in demos]
    if all(has_s):
        return "arc_length"
    if any(has_s):
        other = has_s.index(not has_s[0])
        raise DemoError(
            f"{demos.where(other)}: {'carries' if has_s[other] else 'lacks'} an arc length (s) but demo 0 "
            f"{'does' if has_s[0] else 'does not'}; spatially sample the whole set or none of it"
        )
    return "time"


def normalized_parameter(demo: Demo, parameter: str) -> np.ndarray:
    """The demo's parameter scaled to [0, 1], shape (n_samples,).

    Parameters
    ----------
    demo : Demo
    parameter : {"time", "arc_length"}
        Normalized time ``(t - t0) / (tN - t0)``, or normalized arc length (``demo.s`` when known, else the
        cumulative polyline length).
    """
    if parameter == "time":
        values, what = demo.t, "zero duration; it cannot be parametrized by time"
    elif parameter == "arc_length":
        values, what = arc_length(demo), "the path has zero length; it cannot be parametrized by arc length"
    else:
        raise ValueError(f"parameter must be 'time' or 'arc_length', got {parameter!r}")
    span = float(values[-1] - values[0])
    if span <= 0.0:
        raise DemoError(f"demo '{demo.label}': {what}")
    return (values - values[0]) / span


def common_grid(demos: DemoSet, n_points: int | None = None, parameter: str = "auto") -> np.ndarray:
    """Every demo resampled to ``n_points`` uniform in its own normalized parameter.

    Parameters
    ----------
    demos : DemoSet
        Ragged, each (N_i, d).
    n_points : int, optional
        Common length; None keeps the longest demo's length.
    parameter : {"auto", "time", "arc_length"}
        See :func:`domain`.

    Returns
    -------
    array, shape (n_demos, n_points, n_dims)
    """
    n_points = max(demos.lengths) if n_points is None else n_points
    parameter = domain(demos, parameter)
    resample = resample_arc_length if parameter == "arc_length" else resample_time
    if _all_uniform(demos, n_points, parameter):
        return demos.stacked()
    series = np.empty((len(demos), n_points, demos.n_dims))
    for index, demo in enumerate(demos):
        try:
            # a demo already uniform in its parameter at the right length is its own resampling: left untouched
            if demo.n_samples == n_points and _uniform_rows(normalized_parameter(demo, parameter)[None]):
                series[index] = demo.x
            else:
                series[index] = resample(demo, n_points).x
        except DemoError as error:
            raise DemoError(f"{demos.where(index)} ('{demo.label}') resampling to a common grid: {error}") from None
    return series


@numba.njit(cache=True, nogil=True)
def _uniform_rows(values):  # pragma: no cover - compiled
    """Whether each row of ``values`` (D, n) is, to 1e-12 relative, uniform from its first to its last entry."""
    n_rows, n = values.shape
    step = 1.0 / (n - 1)
    for row in range(n_rows):
        start, span = values[row, 0], values[row, n - 1] - values[row, 0]
        if not span > 0.0:
            return False
        scale = 1.0 / span
        for i in range(n):
            if abs((values[row, i] - start) * scale - i * step) > 1e-12:
                return False
    return True


def _all_uniform(demos: DemoSet, n_points: int, parameter: str) -> bool:
    """Whether every demo already has ``n_points`` samples uniform in its parameter (one compiled pass)."""
    if any(length != n_points for length in demos.lengths):
        return False
    if parameter == "time":
        return _uniform_rows(np.stack([demo.t for demo in demos]))
    if all(demo.s is not None for demo in demos):
        return _uniform_rows(np.stack([demo.s for demo in demos]))
    return False


def warp_onto(path: np.ndarray, values: np.ndarray, n_reference: int) -> np.ndarray:
    """A series carried onto a reference's index along a DTW path: the mean of the samples matched to each index.

    Parameters
    ----------
    path : array of int, shape (n_pairs, 2)
        DTW path as ``(reference index, series index)`` pairs, covering every reference index.
    values : array, shape (n_samples, n_dims)
        The series.
    n_reference : int
        Length of the reference.

    Returns
    -------
    array, shape (n_reference, n_dims)
    """
    path = np.asarray(path, dtype=np.intp)
    counts = np.bincount(path[:, 0], minlength=n_reference)
    matched = values[path[:, 1]]
    sums = np.stack([np.bincount(path[:, 0], weights=column, minlength=n_reference) for column in matched.T], axis=1)
    return sums / counts[:, None]
