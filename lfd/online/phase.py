"""The phase of a live stream along a skill: where on the barycenter path the robot is, by arc length.

A skill is a polyline ``x_0 ... x_{M-1}`` with the arc length ``s_i`` of each vertex (default: the cumulative chord
lengths). Each new position ``p`` is projected onto the segments near the last estimate: the closest point
``x_i + u (x_{i+1} - x_i)``, ``u`` in [0, 1], gives ``s = (1 - u) s_i + u s_{i+1}`` (exactly ``s_i`` at a vertex,
from either of its segments). The search covers the segments within ``window`` (a fraction of the skill's length)
behind and ahead of the last estimate, so that a path that crosses itself is followed along the branch the robot is
on; the first position after a start or a reset searches the whole skill (a start off the path lands on the closest
point). A pause keeps the phase; noise moves it by at most its own size (the projection is 1-Lipschitz along a
segment); backtracking moves it back, unless ``monotone=True``, which keeps the largest phase so far.

The phase ``(s - s_0) / (s_{M-1} - s_0)`` and the distance to the goal ``|x_{M-1} - p|`` are the two values that
:func:`lfd.lerobot.export_lerobot` writes as ``observation.environment_state`` (``"arc_length"``), computed by the
same function (:func:`lfd.lerobot.environment.environment_state`).
"""

from __future__ import annotations

import math

import numba
import numpy as np

from lfd.demos import DemoError

__all__ = ["PhaseEstimator"]


@numba.njit(cache=True, nogil=True)
def _project(path, s, x, low, high):  # pragma: no cover - compiled
    """The arc length of the point of segments ``low .. high - 1`` closest to ``x`` (d,), and its squared distance
    (the first segment wins a tie)."""
    best_sq, best_s = math.inf, s[low]
    for i in range(low, high):
        seg_sq, along = 0.0, 0.0
        for m in range(x.shape[0]):
            seg = path[i + 1, m] - path[i, m]
            seg_sq += seg * seg
            along += (x[m] - path[i, m]) * seg
        u = along / seg_sq if seg_sq > 0.0 else 0.0
        u = min(max(u, 0.0), 1.0)
        dist_sq = 0.0
        for m in range(x.shape[0]):
            diff = x[m] - (path[i, m] + u * (path[i + 1, m] - path[i, m]))
            dist_sq += diff * diff
        if dist_sq < best_sq:
            best_sq, best_s = dist_sq, (1.0 - u) * s[i] + u * s[i + 1]
    return best_s, best_sq


@numba.njit(cache=True, nogil=True)
def _track(path, s, x, last, window, first):  # pragma: no cover - compiled
    """The projection of ``x`` onto the segments whose arc lengths meet ``[last - window, last + window]`` (all
    of them when ``first``)."""
    n_segments = path.shape[0] - 1
    if first:
        return _project(path, s, x, 0, n_segments)
    low = max(np.searchsorted(s, last - window, side="right") - 1, 0)
    high = min(np.searchsorted(s, last + window, side="left"), n_segments)
    return _project(path, s, x, low, max(high, low + 1))


class PhaseEstimator:
    """The arc-length phase of a live position stream along a skill.

    Parameters
    ----------
    path : array, shape (n_points, n_dims)
        The skill (a barycenter), ``n_points >= 2``, finite, of positive length.
    s : array, shape (n_points,), optional
        Arc length of each point, non-decreasing (a spatially sampled skill's ``.s``); default the cumulative
        chord lengths.
    window : float
        Half-width of the search around the last estimate, as a fraction of the skill's length (default 0.1).
    monotone : bool
        Never let the phase go back (a task that only moves forward; backtracking then holds the phase).
    label : str
        Names the skill in error messages.
    """

    def __init__(self, path, s=None, window: float = 0.1, monotone: bool = False, label: str = "skill"):
        path = np.ascontiguousarray(path, dtype=np.float64)
        if path.ndim != 2 or path.shape[0] < 2 or path.shape[1] < 1:
            raise DemoError(f"skill '{label}': a phase needs a path of at least 2 points (n_points, n_dims), got "
                            f"shape {path.shape}")
        if not np.isfinite(path).all():
            raise DemoError(f"skill '{label}': the path has NaN or infinite values")
        if s is None:
            s = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(path, axis=0), axis=1))])
        s = np.ascontiguousarray(s, dtype=np.float64)
        if s.shape != (path.shape[0],) or not np.isfinite(s).all() or np.any(np.diff(s) < 0.0):
            raise DemoError(f"skill '{label}': s must be finite, non-decreasing, one value a point ({path.shape[0]}), "
                            f"got shape {s.shape}")
        if not s[-1] > s[0]:
            raise DemoError(f"skill '{label}': the path has no length; a phase along it is undefined")
        if not (np.isfinite(window) and window > 0.0):
            raise ValueError(f"skill '{label}': window must be a positive fraction of the skill's length, got {window!r}")
        self.path, self.s, self.label = path, s, label
        self.monotone = bool(monotone)
        self.length = float(s[-1] - s[0])
        self._window = float(window) * self.length
        self.reset()

    @property
    def n_dims(self) -> int:
        return self.path.shape[1]

    def reset(self) -> None:
        """Forget the stream: the next position searches the whole skill."""
        self.arc_length = float(self.s[0])
        self._first = True

    def update(self, x) -> float:
        """The arc length along the skill of position ``x`` (n_dims,), in the unit of ``s``; also kept as
        ``.arc_length``, and as the phase in [0, 1] in ``.phase``."""
        x = np.asarray(x, dtype=np.float64)
        if x.shape != (self.n_dims,):
            raise DemoError(f"skill '{self.label}': a position of shape {x.shape} against a skill of {self.n_dims} "
                            "dimensions")
        if not np.isfinite(x).all():
            raise DemoError(f"skill '{self.label}': the position {x.tolist()} has NaN or infinite values; the phase "
                            "stays at the last estimate")
        estimate, _ = _track(self.path, self.s, x, self.arc_length, self._window, self._first)
        if self.monotone and not self._first:
            estimate = max(estimate, self.arc_length)
        self.arc_length, self._first = float(estimate), False
        return self.arc_length

    @property
    def phase(self) -> float:
        """``(s - s_0) / (s_{M-1} - s_0)`` of the last estimate, in [0, 1]."""
        return (self.arc_length - self.s[0]) / self.length
