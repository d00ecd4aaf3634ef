"""The largest spatial step whose samples stay within a Hausdorff distance of the recording (paper Sec. III-A).

``d_H(delta)``, the Hausdorff distance between the raw samples and the SS samples, is not monotone in ``delta``, but
it is along the progression ``delta_1 * 2^k``. The search climbs that progression to the last step with
``d_H <= d_H*``, then bisects between it and the first step beyond, until ``d_H* - d_H(delta) <= d_H,t``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from lfd.demos import Demo, DemoError
from lfd.metrics.geometry import hausdorff
from lfd.sampling.spatial import spatial_sampling

__all__ = ["OptimalDelta", "optimal_delta", "sampling_error"]


@dataclass(frozen=True)
class OptimalDelta:
    """Result of :func:`optimal_delta`.

    Attributes
    ----------
    delta : float
        The chosen step.
    hausdorff : float
        ``d_H`` between the recording and its SS samples at ``delta``.
    history : tuple of (float, float)
        Every ``(delta, d_H)`` evaluated, in order: the progression first, then the bisection (the paper's Fig. 4).
    converged : bool
        True when ``d_H* - d_H(delta) <= d_H,t``. ``d_H`` jumps where an SS point crosses a corner, so the band can
        be stepped over: then the bisection closes on the jump and the largest admissible step found is returned.
    """

    delta: float
    hausdorff: float
    history: tuple[tuple[float, float], ...]
    converged: bool


def sampling_error(t: np.ndarray, x: np.ndarray, delta: float, tolerance: float | None = None) -> float:
    """Hausdorff distance between the samples ``x`` (n, d) and their spatial sampling at ``delta``."""
    return hausdorff(x, spatial_sampling(t, x, delta, tolerance).x)


def optimal_delta(
    t: np.ndarray,
    x: np.ndarray,
    max_hausdorff: float,
    tolerance: float,
    delta_start: float,
    max_bisections: int = 60,
    label: str = "demo",
) -> OptimalDelta:
    """Find the largest ``delta`` with ``d_H(delta) <= max_hausdorff``, within ``tolerance`` of it from below.

    Parameters
    ----------
    t : array, shape (n_samples,)
    x : array, shape (n_samples, n_dims)
        The recording.
    max_hausdorff : float
        ``d_H*``, the admissible Hausdorff distance, in the unit of ``x``.
    tolerance : float
        ``d_H,t``: stop when ``0 <= d_H* - d_H(delta) <= tolerance``.
    delta_start : float
        ``delta_1``, the first step of the progression ``delta_1 * 2^k``; it must satisfy ``d_H <= d_H*``.
    max_bisections : int
        Bound on the refinement steps; the best admissible step found so far is returned when it is reached.

    Returns
    -------
    OptimalDelta
    """
    demo = Demo(t=t, x=x, label=label)
    for name, value in (("max_hausdorff", max_hausdorff), ("tolerance", tolerance), ("delta_start", delta_start)):
        if not math.isfinite(value) or value <= 0.0:
            raise ValueError(f"optimal_delta: {name} must be positive and finite, got {value!r}")
    history: list[tuple[float, float]] = []

    def error(delta: float) -> float | None:
        """d_H at ``delta``, or None when the path is shorter than ``delta``."""
        try:
            value = sampling_error(demo.t, demo.x, delta)
        except DemoError:
            return None
        history.append((delta, value))
        return value

    good, good_error = delta_start, error(delta_start)
    if good_error is None:
        raise DemoError(f"demo '{label}': the path is shorter than delta_start = {delta_start:g}")
    if good_error > max_hausdorff:
        raise DemoError(
            f"demo '{label}': d_H = {good_error:.6g} already exceeds max_hausdorff = {max_hausdorff:g} at "
            f"delta_start = {delta_start:g}; start from a smaller delta"
        )
    bad = None
    while bad is None:
        candidate = good * 2.0
        value = error(candidate)
        if value is None or value > max_hausdorff:
            bad = candidate
        else:
            good, good_error = candidate, value
    for _ in range(max_bisections):
        if max_hausdorff - good_error <= tolerance or bad - good <= 1e-9 * good:
            break
        middle = 0.5 * (good + bad)
        value = error(middle)
        if value is not None and value <= max_hausdorff:
            good, good_error = middle, value
        else:
            bad = middle
    converged = max_hausdorff - good_error <= tolerance
    return OptimalDelta(delta=good, hausdorff=good_error, history=tuple(history), converged=converged)
