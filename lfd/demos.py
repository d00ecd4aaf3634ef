"""The data model: a demonstration and a ragged set of them, with the one validation path.

A demonstration is a recording of one execution of a skill: times ``t`` (N,) in seconds and positions ``x`` (N, d),
time-major, and optionally orientations ``q`` (N, 4): unit quaternions in scipy's scalar-last order ``(x, y, z, w)``
(:mod:`scipy.spatial.transform`), the one order lfd uses everywhere. A :class:`DemoSet` holds several demonstrations of the same skill (one LASA shape, one AutoLab symbol);
they may have different lengths N_i but must share the dimension d.

Every check on user data lives here, so that an error always names the demonstration and the problem.
"""

from __future__ import annotations

from collections.abc import Iterable, Iterator, Sequence
from dataclasses import InitVar, dataclass, field, replace

import numba
import numpy as np

__all__ = [
    "UNIT_TOLERANCE",
    "Demo",
    "DemoError",
    "DemoSet",
    "check_orientations",
    "check_samples",
    "first_problems",
    "unit_quaternions",
]

UNIT_TOLERANCE = 1e-6
"""How far from 1 the norm of an input quaternion may be."""


class DemoError(ValueError):
    """A demonstration, or a set of them, is not usable; the message names which and why."""


_KEEP = object()  # with_data's default for q: the demo's own orientations


def _readonly(array: np.ndarray) -> np.ndarray:
    array = np.array(array, dtype=np.float64, order="C", copy=True)
    array.flags.writeable = False
    return array


@numba.njit(cache=True, nogil=True, fastmath={"reassoc"})  # reassociation only: NaN and inf keep their meaning
def _all_good(t, x):  # pragma: no cover - compiled
    """Branch-free reductions that the compiler vectorizes: ``v * 0`` is NaN exactly for NaN or infinite ``v``."""
    poison = 0.0
    for i in range(t.shape[0]):
        poison += t[i] * 0.0
    flat = x.reshape(-1)
    for i in range(flat.shape[0]):
        poison += flat[i] * 0.0
    smallest_step = 0.0
    for i in range(1, t.shape[0]):
        smallest_step = min(smallest_step, t[i] - t[i - 1])
    return poison == 0.0 and smallest_step >= 0.0


@numba.njit(cache=True, nogil=True)
def first_problems(t, x):  # pragma: no cover - compiled
    """First non-finite time, first non-finite position row, first decreasing time (-1 where there is none).

    A fast pass of reductions answers for good data; only bad data pays for the search of the first index.
    """
    bad_t, bad_x, decreasing = -1, -1, -1
    if _all_good(t, x):
        return bad_t, bad_x, decreasing
    for i in range(t.shape[0]):
        if bad_t < 0 and not np.isfinite(t[i]):
            bad_t = i
        if bad_x < 0:
            for m in range(x.shape[1]):
                if not np.isfinite(x[i, m]):
                    bad_x = i
                    break
        if decreasing < 0 and i > 0 and t[i] < t[i - 1]:
            decreasing = i
    return bad_t, bad_x, decreasing


@numba.njit(cache=True, nogil=True)
def unit_quaternions(q, tolerance):  # pragma: no cover - compiled
    """``q`` (n, 4) divided by its norms, or an empty array when a norm is more than ``tolerance`` off 1 (or not
    finite): one pass, for the callers that check the values themselves (:func:`check_orientations` without a scan,
    the online pose stream, which so normalizes its input as the batch does)."""
    out = np.empty_like(q)
    for i in range(q.shape[0]):
        norm = np.sqrt(q[i, 0] * q[i, 0] + q[i, 1] * q[i, 1] + q[i, 2] * q[i, 2] + q[i, 3] * q[i, 3])
        if not abs(norm - 1.0) <= tolerance:
            return out[:0]
        for k in range(4):
            out[i, k] = q[i, k] / norm
    return out


def check_samples(t, x, label: str = "demo", scan: bool = True) -> tuple[np.ndarray, np.ndarray]:
    """Validate one recording; return ``t`` (N,) and ``x`` (N, d) as float64 arrays (not copied when they already are).

    ``scan=False`` checks the shapes only, for a caller that runs the value checks itself (in a compiled pass) and
    comes back here for the message when it finds a problem. ``x=None`` (an orientation-only recording) checks the
    times alone and returns ``x`` of shape (N, 0).

    Raises
    ------
    DemoError
        Naming ``label`` and the problem: shapes, fewer than 2 samples, NaN or infinite values, decreasing times.
    """
    t = np.ascontiguousarray(t, dtype=np.float64)
    if x is None:  # the times are their own one-column stand-in for the positions
        _, x = check_samples(t, t.reshape(-1, 1) if t.ndim == 1 else t, label, scan)
        return t, np.empty((t.shape[0], 0))
    x = np.ascontiguousarray(x, dtype=np.float64)
    if x.ndim == 1:
        x = x[:, None]
    t_shape, x_shape = t.shape, x.shape  # (each .shape builds a tuple: read once, on the hot path of SS)
    if len(t_shape) != 1 or len(x_shape) != 2 or x_shape[1] == 0 or t_shape[0] != x_shape[0] or t_shape[0] < 2:
        where = f"demo '{label}'"
        if len(t_shape) != 1:
            raise DemoError(f"{where}: t must be 1-D (n_samples,), got shape {t_shape}")
        if len(x_shape) != 2:
            raise DemoError(f"{where}: x must be 2-D (n_samples, n_dims), got shape {x_shape}")
        if x_shape[1] == 0:
            raise DemoError(f"{where}: x has no dimensions (shape {x_shape})")
        if t_shape[0] != x_shape[0]:
            raise DemoError(f"{where}: t has {t_shape[0]} samples but x has {x_shape[0]}")
        raise DemoError(f"{where}: {t_shape[0]} sample(s); a demonstration needs at least 2")
    if not scan:
        return t, x
    where = f"demo '{label}'"
    bad_t, bad_x, decreasing = first_problems(t, x)
    for name, values, first in (("t", t, bad_t), ("x", x, bad_x)):
        if first >= 0:
            kind = "NaN" if np.isnan(values).any() else "infinite"
            count = int((~np.isfinite(values)).sum())
            raise DemoError(f"{where}: {name} has {kind} values ({count} entries, first at sample {first})")
    if decreasing >= 0:
        raise DemoError(
            f"{where}: times are not non-decreasing (t[{decreasing}] = {t[decreasing]:g} < "
            f"t[{decreasing - 1}] = {t[decreasing - 1]:g})"
        )
    return t, x


def check_orientations(
    q, n_samples: int, label: str = "demo", normalize: bool = False, scan: bool = True
) -> np.ndarray:
    """Validate the orientations of one recording; return ``q`` (N, 4) as float64 (normalized when asked).

    Parameters
    ----------
    q : array, shape (n_samples, 4)
        Unit quaternions, scalar last ``(x, y, z, w)``; ``q`` and ``-q`` are the same rotation.
    n_samples : int
        The recording's number of samples (the length of its ``t``).
    label : str
        Names the demonstration in error messages.
    normalize : bool
        Divide each quaternion by its norm first; without it, a norm more than :data:`UNIT_TOLERANCE` from 1 is
        refused.
    scan : bool
        ``False`` checks the shape only, for a compiled pass that checks the values itself (see ``check_samples``),
        and divides quaternions that are all within the tolerance by their norm: pose spatial sampling at small
        steps, or on float32 input, needs them unit to the last digit (others come back as given, for that pass to
        refuse).

    Raises
    ------
    DemoError
        Naming ``label`` and the problem: shape, length, NaN or infinite values, zero or non-unit norm.
    """
    q = np.ascontiguousarray(q, dtype=np.float64)
    where = f"demo '{label}'"
    if q.ndim != 2 or q.shape[1] != 4:
        raise DemoError(f"{where}: q must be (n_samples, 4) quaternions (x, y, z, w), got shape {q.shape}")
    if q.shape[0] != n_samples:
        raise DemoError(f"{where}: t has {n_samples} samples but q has {q.shape[0]}")
    if not scan and not normalize:  # the caller's compiled pass checks the values; a unit-enough input is normalized
        unit = unit_quaternions(q, UNIT_TOLERANCE)
        return unit if unit.shape[0] == q.shape[0] else q
    finite = np.isfinite(q).all(axis=1)
    if not finite.all():
        kind = "NaN" if np.isnan(q).any() else "infinite"
        raise DemoError(
            f"{where}: q has {kind} values ({int((~np.isfinite(q)).sum())} entries, first at sample "
            f"{int(np.argmin(finite))})"
        )
    norms = np.linalg.norm(q, axis=1)
    if normalize:
        if (norms == 0.0).any():
            raise DemoError(f"{where}: q has a zero quaternion at sample {int(np.argmin(norms))}; it is no rotation")
        q = q / norms[:, None]
        norms = np.linalg.norm(q, axis=1)
    off = np.abs(norms - 1.0)
    if off.max() > UNIT_TOLERANCE:
        first = int(np.argmax(off > UNIT_TOLERANCE))
        raise DemoError(
            f"{where}: q is not unit length ({int((off > UNIT_TOLERANCE).sum())} quaternions, first at sample "
            f"{first} with norm {norms[first]:.9g}; tolerance {UNIT_TOLERANCE:g}); pass normalize=True to divide by the norm"
        )
    return q


@dataclass(frozen=True, eq=False)
class Demo:
    """One demonstration.

    Parameters
    ----------
    t : array, shape (n_samples,)
        Sample times in seconds, non-decreasing.
    x : array, shape (n_samples, n_dims)
        Positions (a 1-D array is read as one dimension), in the data's unit (m for AutoLab, mm or unit box for LASA).
    label : str
        Name used in messages and outputs, e.g. ``"Angle/3"`` or ``"17/0"``.
    s : array, shape (n_samples,), optional
        Arc length of each sample when known (after spatial sampling; for a pose demo, the pose arc length of
        :func:`lfd.pose_spatial_sampling`).
    q : array, shape (n_samples, 4), optional
        Orientation of each sample: unit quaternions, scalar last ``(x, y, z, w)`` as in scipy.
    normalize : bool
        Construction only: divide each quaternion of ``q`` by its norm instead of refusing non-unit ones.

    The arrays are copied to contiguous, read-only float64. Construction validates: a bad demo raises
    :class:`DemoError` naming ``label``.
    """

    t: np.ndarray
    x: np.ndarray
    label: str = "demo"
    s: np.ndarray | None = None
    q: np.ndarray | None = None
    normalize: InitVar[bool] = False

    def __post_init__(self, normalize: bool) -> None:
        t, x = check_samples(self.t, self.x, self.label)
        where = f"demo '{self.label}'"
        s = None
        if self.s is not None:
            s = np.asarray(self.s, dtype=np.float64)
            if s.shape != t.shape or not np.isfinite(s).all():
                raise DemoError(f"{where}: s must be finite with the shape of t {t.shape}, got {s.shape}")
            s = _readonly(s)
        q = None if self.q is None else _readonly(check_orientations(self.q, t.shape[0], self.label, normalize))
        object.__setattr__(self, "t", _readonly(t))
        object.__setattr__(self, "x", _readonly(x))
        object.__setattr__(self, "s", s)
        object.__setattr__(self, "q", q)

    @property
    def n_samples(self) -> int:
        return self.x.shape[0]

    @property
    def n_dims(self) -> int:
        return self.x.shape[1]

    @property
    def has_orientation(self) -> bool:
        return self.q is not None

    @property
    def duration(self) -> float:
        return float(self.t[-1] - self.t[0])

    def path_length(self) -> float:
        """Length of the polyline through the samples, in the unit of ``x``."""
        return float(np.linalg.norm(np.diff(self.x, axis=0), axis=1).sum())

    def with_data(
        self, t: np.ndarray, x: np.ndarray, s: np.ndarray | None = None, q: np.ndarray | None | object = _KEEP
    ) -> Demo:
        """A new demo with the same label and new samples (validated).

        ``q`` gives the new samples' orientations; by default the demo keeps its own, so that new samples of another
        length without new orientations are refused (never silently dropped); ``q=None`` drops them.
        """
        return replace(self, t=t, x=x, s=s, q=self.q if q is _KEEP else q)


@dataclass(frozen=True, eq=False)
class DemoSet(Sequence[Demo]):
    """A ragged set of demonstrations of one skill.

    Parameters
    ----------
    demos : sequence of Demo
        At least one; all with the same ``n_dims``.
    name : str
        The group's name (shape or symbol), used in messages, outputs and as the LeRobot task.
    truth : array, shape (n_points, n_dims), optional
        The true path when it is known (synthetic data), for ground-truth errors.
    truth_q : array, shape (n_points, 4), optional
        The true orientation at each point of ``truth`` (unit quaternions, x, y, z, w); needs ``truth``.
    meta : dict
        Free-form facts about the source (unit, scale factor, sampling period, ...).
    """

    demos: tuple[Demo, ...]
    name: str = "demos"
    truth: np.ndarray | None = None
    meta: dict = field(default_factory=dict)
    truth_q: np.ndarray | None = None

    def __post_init__(self) -> None:
        demos = tuple(self.demos)
        object.__setattr__(self, "demos", demos)
        if not demos:
            raise DemoError(f"set '{self.name}': no demonstrations")
        for index, demo in enumerate(demos):
            if not isinstance(demo, Demo):
                raise DemoError(f"demo {index} of '{self.name}': expected a Demo, got {type(demo).__name__}")
        dims = {demo.n_dims for demo in demos}
        if len(dims) > 1:
            first = demos[0].n_dims
            other = next(i for i, demo in enumerate(demos) if demo.n_dims != first)
            raise DemoError(
                f"demo {other} of '{self.name}' ('{demos[other].label}'): {demos[other].n_dims} dimensions, "
                f"but demo 0 has {first}; a set needs one dimension"
            )
        if self.truth is not None:
            truth = np.asarray(self.truth, dtype=np.float64)
            if truth.ndim != 2 or truth.shape[1] != demos[0].n_dims or not np.isfinite(truth).all():
                raise DemoError(f"set '{self.name}': truth must be finite (n_points, {demos[0].n_dims}), got {truth.shape}")
            object.__setattr__(self, "truth", _readonly(truth))
        oriented = [demo.has_orientation for demo in demos]
        if any(oriented) and not all(oriented):
            other = oriented.index(not oriented[0])
            raise DemoError(
                f"demo {other} of '{self.name}' ('{demos[other].label}'): "
                f"{'has' if oriented[other] else 'has no'} orientation q, but demo 0 {'has' if oriented[0] else 'has none'}; "
                "a set's demos all carry orientation or none does"
            )
        if self.truth_q is not None:
            if self.truth is None:
                raise DemoError(f"set '{self.name}': truth_q needs the true positions truth")
            truth_q = check_orientations(self.truth_q, self.truth.shape[0], f"{self.name}/truth")
            object.__setattr__(self, "truth_q", _readonly(truth_q))

    @classmethod
    def from_arrays(
        cls,
        xs: Iterable[np.ndarray],
        ts: Iterable[np.ndarray] | None = None,
        name: str = "demos",
        truth: np.ndarray | None = None,
        meta: dict | None = None,
        qs: Iterable[np.ndarray] | None = None,
        normalize: bool = False,
        truth_q: np.ndarray | None = None,
    ) -> DemoSet:
        """Build a set from position arrays (each (N_i, d)) and optionally orientations (each (N_i, 4), x, y, z, w).

        Times default to ``linspace(0, 1, N_i)``; ``normalize`` divides each quaternion by its norm.
        """
        xs = list(xs)
        ts = [np.linspace(0.0, 1.0, len(x)) for x in xs] if ts is None else list(ts)
        qs = [None] * len(xs) if qs is None else list(qs)
        if len(ts) != len(xs):
            raise DemoError(f"set '{name}': {len(xs)} position arrays but {len(ts)} time arrays")
        if len(qs) != len(xs):
            raise DemoError(f"set '{name}': {len(xs)} position arrays but {len(qs)} orientation arrays")
        demos = []
        for index, (t, x, q) in enumerate(zip(ts, xs, qs, strict=True)):
            try:
                demos.append(Demo(t=t, x=x, label=f"{name}/{index}", q=q, normalize=normalize))
            except DemoError as error:
                raise DemoError(f"demo {index} of '{name}': {str(error).split(': ', 1)[1]}") from None
        return cls(tuple(demos), name=name, truth=truth, meta=dict(meta or {}), truth_q=truth_q)

    def __len__(self) -> int:
        return len(self.demos)

    def __iter__(self) -> Iterator[Demo]:
        return iter(self.demos)

    def __getitem__(self, index):  # noqa: ANN001 - int or slice, as Sequence
        if isinstance(index, slice):
            return self.replace_demos(self.demos[index])
        return self.demos[index]

    @property
    def n_dims(self) -> int:
        return self.demos[0].n_dims

    @property
    def has_orientation(self) -> bool:
        """Whether the demonstrations carry orientations ``q`` (all of them do, or none)."""
        return self.demos[0].has_orientation

    @property
    def lengths(self) -> list[int]:
        return [demo.n_samples for demo in self.demos]

    def where(self, index: int) -> str:
        """How messages name demo ``index``: ``demo 3 of 'Angle'``."""
        return f"demo {index} of '{self.name}'"

    def require(self, min_demos: int = 1, who: str | None = None) -> None:
        """Raise :class:`DemoError` unless the set has ``min_demos`` demonstrations (``who`` names the caller)."""
        if len(self) < min_demos:
            prefix = f"{who}: " if who else ""
            raise DemoError(f"{prefix}set '{self.name}' has {len(self)} demonstration(s); it needs at least {min_demos}")

    def replace_demos(self, demos: Sequence[Demo], **changes) -> DemoSet:
        """The same set (name, truth, meta) with other demonstrations, e.g. after resampling."""
        return replace(self, demos=tuple(demos), **changes)

    def map(self, function, what: str = "") -> DemoSet:
        """Apply ``function(demo) -> Demo`` to every demo; an error names the demo it came from."""
        out = []
        for index, demo in enumerate(self.demos):
            try:
                out.append(function(demo))
            except DemoError as error:
                raise type(error)(f"{self.where(index)} ('{demo.label}'){' ' + what if what else ''}: {error}") from None
        return self.replace_demos(out)

    def stacked(self) -> np.ndarray:
        """Positions as one (D, N, d) array; only for sets whose demos share their length."""
        lengths = set(self.lengths)
        if len(lengths) != 1:
            raise DemoError(f"set '{self.name}': demos have different lengths {sorted(lengths)}; resample them first")
        return np.stack([demo.x for demo in self.demos])
