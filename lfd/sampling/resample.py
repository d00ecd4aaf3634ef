"""Resampling to a fixed number of points: uniform in normalized arc length, or uniform in normalized time.

Both interpolate linearly on the demonstration's polyline, and orientations ``q`` (x, y, z, w) by slerp between the
same knots (scipy's ``Slerp``, the shorter arc). They give equal-length demonstrations, which the Euclidean mean, the
synchrony metrics and the LeRobot writer need.
"""

from __future__ import annotations

import numpy as np

from lfd.demos import Demo, DemoError

__all__ = ["arc_length", "continuous_signs", "resample_arc_length", "resample_time", "slerp_at"]


def _check_points(n_points: int, demo: Demo) -> int:
    if int(n_points) != n_points or n_points < 2:
        raise ValueError(f"demo '{demo.label}': n_points must be an integer >= 2, got {n_points!r}")
    return int(n_points)


def arc_length(demo: Demo) -> np.ndarray:
    """Arc length of each sample, shape (n_samples,): ``demo.s`` when known, else the cumulative polyline length."""
    if demo.s is not None:
        return demo.s
    steps = np.linalg.norm(np.diff(demo.x, axis=0), axis=1)
    return np.concatenate([[0.0], np.cumsum(steps)])


def _interp(grid: np.ndarray, knots: np.ndarray, values: np.ndarray) -> np.ndarray:
    """Linear interpolation of the columns of ``values`` (n, d) at ``grid``, knots non-decreasing."""
    return np.stack([np.interp(grid, knots, column) for column in values.T], axis=1)


def _slerp(grid: np.ndarray, knots: np.ndarray, q: np.ndarray | None) -> np.ndarray | None:
    """Orientations ``q`` (n, 4) slerped at ``grid`` between strictly increasing ``knots``; None stays None."""
    if q is None:
        return None
    from scipy.spatial.transform import Rotation, Slerp  # scipy.spatial loads with the first orientation

    return Slerp(knots, Rotation.from_quat(q))(np.clip(grid, knots[0], knots[-1])).as_quat()


def resample_arc_length(demo: Demo, n_points: int) -> Demo:
    """Resample ``demo`` at ``n_points`` uniform in normalized arc length.

    Parameters
    ----------
    demo : Demo
        Any demonstration; its arc length is ``demo.s`` when known (after spatial sampling) or the polyline's.
    n_points : int
        Number of output points, >= 2.

    Returns
    -------
    Demo
        ``x`` (n_points, n_dims) equally spaced along the path, ``s`` its arc length, ``t`` the recording's time at
        each point, ``q`` (n_points, 4) slerped when the demo carries orientations. Pauses carry no arc length and
        vanish. Without ``demo.s`` the arc length is the positions' polyline; for a pose demo, sample it first
        (:func:`lfd.sample_demo` with ``lam``) to resample along the pose arc length.
    """
    n_points = _check_points(n_points, demo)
    s = arc_length(demo)
    total = float(s[-1] - s[0])
    if total <= 0.0:
        raise DemoError(f"demo '{demo.label}': the path has zero length; it cannot be parametrized by arc length")
    keep = np.concatenate([[True], np.diff(s) > 0.0])  # drop repeated positions so the knots increase strictly
    grid = np.linspace(s[0], s[-1], n_points)
    x = _interp(grid, s[keep], demo.x[keep])
    t = np.interp(grid, s[keep], demo.t[keep])
    q = _slerp(grid, s[keep], None if demo.q is None else demo.q[keep])
    return demo.with_data(t=t, x=x, s=grid - s[0], q=q)


def resample_time(demo: Demo, n_points: int) -> Demo:
    """Resample ``demo`` at ``n_points`` uniform in time from its first to its last sample.

    Returns
    -------
    Demo
        ``t`` (n_points,) uniform, ``x`` (n_points, n_dims) interpolated, ``q`` slerped when the demo carries
        orientations; time-parametrized, so ``s`` is None.
    """
    n_points = _check_points(n_points, demo)
    if demo.duration <= 0.0:
        raise DemoError(f"demo '{demo.label}': zero duration; it cannot be parametrized by time")
    grid = np.linspace(demo.t[0], demo.t[-1], n_points)
    keep = np.concatenate([[True], np.diff(demo.t) > 0.0])  # repeated times: the first sample, so knots increase
    q = _slerp(grid, demo.t[keep], None if demo.q is None else demo.q[keep])
    return demo.with_data(t=grid, x=_interp(grid, demo.t, demo.x), s=None, q=q)


def slerp_at(grid: np.ndarray, knots: np.ndarray, q: np.ndarray) -> np.ndarray:
    """Orientations ``q`` (n, 4) slerped at ``grid`` (n_points,) on non-decreasing ``knots`` (n,), signs continuous.

    Of repeated knots the first sample is kept, as the resamplers above do; the grid is clipped into the knots.
    """
    keep = np.concatenate([[True], np.diff(knots) > 0.0])
    return continuous_signs(_slerp(grid, knots[keep], q[keep]))


def continuous_signs(q: np.ndarray) -> np.ndarray:
    """The same rotations (n, 4) with signs flipped so that consecutive dot products are >= 0 and ``q[0]``'s w >= 0."""
    q = np.array(q, dtype=np.float64)
    flips = np.cumprod(np.where(np.einsum("ij,ij->i", q[1:], q[:-1]) < 0.0, -1.0, 1.0))
    q[1:] *= flips[:, None]
    return q if q[0, 3] >= 0.0 else -q
