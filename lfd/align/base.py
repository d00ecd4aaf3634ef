"""The aligner contract shared by every barycenter method.

An :class:`Aligner` is built from plain parameters (``__init__`` only stores them) and turned loose on a
:class:`~lfd.demos.DemoSet` with :meth:`Aligner.fit`, which validates the set once and returns an :class:`Alignment`.
Each method lives in its own module and implements ``_fit``. The contract is the same in the time domain and after
spatial sampling: the aligner only sees ragged position arrays (and their parameters ``t`` / ``s``).
"""

from __future__ import annotations

import logging
from abc import ABC, abstractmethod
from dataclasses import dataclass, field
from typing import final

import numpy as np

from lfd.align.orientation import check_orientation_output
from lfd.demos import DemoError, DemoSet

__all__ = ["Aligner", "Alignment", "reversed_demos"]

log = logging.getLogger(__name__)


@dataclass(frozen=True, eq=False)
class Alignment:
    """What an aligner returns.

    Attributes
    ----------
    barycenter : array, shape (n_points, n_dims)
        The extracted skill.
    aligned : array, shape (n_demos, n_points, n_dims)
        The demonstrations on the barycenter's parameter grid, in demo order.
    method : str
        The aligner's name (``"gmr"``, ``"dba"``, ...).
    learned : dict
        What the method learned: DTW paths, rigid transforms, GMR variance (n_points, n_dims, n_dims), warps, losses.
    converged : bool
        False when an iterative method hit its iteration limit (a warning is logged too).
    barycenter_q, aligned_q : arrays, shapes (n_points, 4) and (n_demos, n_points, 4), or None
        The orientation part of a pose skill (unit quaternions, x, y, z, w) on the same grid, when the demos carry
        orientations (:mod:`lfd.align.orientation`); None otherwise.
    """

    barycenter: np.ndarray
    aligned: np.ndarray
    method: str
    learned: dict = field(default_factory=dict)
    converged: bool = True
    barycenter_q: np.ndarray | None = None
    aligned_q: np.ndarray | None = None

    def __post_init__(self) -> None:
        object.__setattr__(self, "barycenter", np.asarray(self.barycenter, dtype=np.float64))
        object.__setattr__(self, "aligned", np.asarray(self.aligned, dtype=np.float64))
        object.__setattr__(self, "converged", bool(self.converged))
        for name in ("barycenter_q", "aligned_q"):
            if getattr(self, name) is not None:
                object.__setattr__(self, name, np.asarray(getattr(self, name), dtype=np.float64))

    @property
    def n_points(self) -> int:
        return self.barycenter.shape[0]


class Aligner(ABC):
    """Align demonstrations and compute their barycenter.

    Subclasses set ``name`` and ``min_demos`` and implement :meth:`_fit`; they store their parameters in ``__init__``
    and nothing else. Those that also align orientations (pose demos, :mod:`lfd.align.orientation`) set
    ``orientation = True``; the others refuse demos that carry them.
    """

    name: str = "aligner"
    min_demos: int = 1
    orientation: bool = False

    @final
    def fit(self, demos: DemoSet) -> Alignment:
        """Align ``demos`` (ragged, each (N_i, d)) and return their :class:`Alignment`."""
        if not isinstance(demos, DemoSet):
            raise DemoError(f"{self.name}: expected a DemoSet, got {type(demos).__name__}")
        demos.require(self.min_demos, who=self.name)
        backwards = reversed_demos(demos)
        if backwards:
            names = ", ".join(f"{demos.where(index)} ('{demos[index].label}')" for index in backwards)
            log.warning("%s: set '%s': %s run%s against the others' direction (reversed, it lies closer to them); "
                        "averaged as it is, the skill is wrong: reverse or drop it", self.name, demos.name, names,
                        "s" if len(backwards) == 1 else "")
        if demos.has_orientation and not self.orientation:
            raise DemoError(f"{self.name}: aligns positions only, but set '{demos.name}' carries orientations (q); "
                            "use euclidean or gmr for pose skills")
        try:
            alignment = self._fit(demos)
        except DemoError as error:
            if str(error).startswith(f"{self.name}: "):
                raise
            raise DemoError(f"{self.name}: {error}") from None
        _check_output(alignment, demos, self.name)
        if not alignment.converged:
            log.warning("%s did not converge within its iteration limit on '%s'", self.name, demos.name)
        return alignment

    @abstractmethod
    def _fit(self, demos: DemoSet) -> Alignment: ...

    def __repr__(self) -> str:
        params = ", ".join(f"{key}={value!r}" for key, value in vars(self).items() if not key.endswith("_"))
        return f"{type(self).__name__}({params})"


def _check_output(alignment: Alignment, demos: DemoSet, method: str) -> None:
    """The contract every aligner's output keeps: shapes (M, d) and (D, M, d), finite values."""
    barycenter, aligned = alignment.barycenter, alignment.aligned
    n_demos, n_dims = len(demos), demos.n_dims
    if barycenter.ndim != 2 or barycenter.shape[1] != n_dims:
        raise DemoError(f"{method}: barycenter has shape {barycenter.shape}, expected (n_points, {n_dims})")
    if aligned.shape != (n_demos, *barycenter.shape):
        raise DemoError(f"{method}: aligned demos have shape {aligned.shape}, expected {(n_demos, *barycenter.shape)}")
    as_finite(barycenter, method, "the barycenter")
    as_finite(aligned, method, "the aligned demos")
    check_orientation_output(alignment, demos, method)


def as_finite(values: np.ndarray, method: str, what: str) -> np.ndarray:
    """Check that a method's output is finite; a NaN here is a bug or a degenerate input, said plainly."""
    values = np.asarray(values, dtype=np.float64)
    if not np.isfinite(values).all():
        raise DemoError(f"{method}: {what} has non-finite values")
    return values


#: Points per demo of the direction check (:func:`reversed_demos`), uniform in chord length.
DIRECTION_POINTS = 32


def reversed_demos(demos: DemoSet) -> list[int]:
    """The demos drawn backwards: those that, reversed, lie clearly closer to most of the others.

    Each demo is resampled to :data:`DIRECTION_POINTS` points uniform in its chord length. For a pair (i, j),
    ``forward`` is the mean distance between corresponding points and ``backward`` the same with demo i reversed; the
    pair disagrees when ``backward < forward / 2`` and ``forward - backward`` exceeds a tenth of the pair's mean
    extent (bounding-box diagonal), so that noise on a short or out-and-back path does not count. A demo that
    disagrees with more than half of the others is returned (both demos of a disagreeing pair).

    Parameters
    ----------
    demos : DemoSet
        Ragged, each (N_i, d).

    Returns
    -------
    list of int
        Indices into ``demos``, ascending; empty when the directions agree (or with one demo).
    """
    if len(demos) < 2:
        return []
    curves = np.stack([_chord_resample(demo.x, DIRECTION_POINTS) for demo in demos])  # (D, P, d)
    extent = np.array([np.linalg.norm(np.ptp(demo.x, axis=0)) for demo in demos])  # (D,)
    disagree = np.zeros(len(demos), dtype=np.int64)
    for index, curve in enumerate(curves):
        forward = np.linalg.norm(curves - curve, axis=2).mean(axis=1)  # (D,)
        backward = np.linalg.norm(curves - curve[::-1], axis=2).mean(axis=1)
        scale = 0.1 * 0.5 * (extent + extent[index])
        disagree[index] = int(np.sum((backward < 0.5 * forward) & (forward - backward > scale)))
    return [int(index) for index in np.flatnonzero(disagree > 0.5 * (len(demos) - 1))]


def _chord_resample(x: np.ndarray, n_points: int) -> np.ndarray:
    """``x`` (N, d) at ``n_points`` points uniform in its cumulative chord length (n_points, d); a still demo stays."""
    length = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(x, axis=0), axis=1))])
    if length[-1] <= 0.0:
        return np.repeat(x[:1], n_points, axis=0)
    grid = np.linspace(0.0, length[-1], n_points)
    return np.column_stack([np.interp(grid, length, column) for column in x.T])
