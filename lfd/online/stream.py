"""Streaming spatial sampling: Algorithm 1 one sample at a time, as a recording arrives.

Algorithm 1 decides each segment ``x[j] -> x[j+1]`` from the last output ``c`` and the segment alone, so it runs
online by construction: :class:`SpatialStream` keeps the last output, the previous sample, the output count and a
few constants in one small float64 array (O(1) memory, whatever the stream's length) and a compiled step processes
each new sample with the batch kernels' floating-point operations in their order (:func:`lfd.spatial_sampling`'s
``_kernel_nd`` and ``_kernel_3d``, which compute the same bits; :func:`lfd.pose_spatial_sampling`'s ``_pose_kernel``,
whose helpers the pose step calls on a two-row window). The outputs of all the pushes of a recording, then
:meth:`~SpatialStream.finish`, are the batch's outputs with ``include_end=True``, bit for bit (tested on AutoLab 17,
all of LASA, the synthetic pose data, and recordings cut into random chunks).

Differences from the batch, all at the edges:

* The start point (output 0) is held back until the path has moved one step, and comes out with output 1: a stream
  that never moves gives no output and no error (the batch raises "shorter than delta" there).
* Times must increase strictly: a duplicate stamp is refused like a sample out of order (the batch accepts equal
  times). A refused sample (NaN or infinite values, a time not after the last accepted one, a quaternion that is not
  unit) raises :class:`lfd.DemoError` naming its index in the stream, and changes nothing: the next good sample goes
  on. A chunk with a bad sample is refused whole, for the same reason.
"""

from __future__ import annotations

import math

import numba
import numpy as np
from numba import types

from lfd.demos import UNIT_TOLERANCE, DemoError, unit_quaternions
from lfd.sampling._kernel import (
    _NORM_SQ_HIGH,
    _NORM_SQ_LOW,
    _angle,
    _check_lam,
    _check_step,
    _emit,
    _insertion_fraction,
    _point,
    _pose_distance_sq,
    _pose_insertion_fraction,
    _surely_deleted,
)
from lfd.sampling.pose import PoseSamples, pose_distance
from lfd.sampling.spatial import SpatialSamples

__all__ = ["PoseStream", "SpatialStream"]

_FLOAT64 = np.dtype(np.float64)
# What a step returns besides a count of outputs (>= 0): the first bad sample's problem (its index in the chunk is
# written to the state's _BAD slot), or that the output buffer needs more rows (how many: the _ROOM slot).
_BAD_TIME, _BAD_VALUE, _NOT_AFTER, _NOT_UNIT, _NEED_ROOM, _OTHER_SHAPE = -1, -2, -3, -4, -5, -6
_PROBLEMS = {
    _BAD_TIME: "its time is NaN or infinite",
    _BAD_VALUE: "a value is NaN or infinite",
    _NOT_AFTER: "its time is not after the last accepted sample's",
    _NOT_UNIT: f"its quaternion is not unit (norm more than {UNIT_TOLERANCE:g} from 1)",
}
# The state's slots: samples accepted, outputs so far (the held start counts), the previous sample's time, the start's
# time, the chunk index of a refused sample, rows a push needs, the constants; then the previous sample's position and
# the last output's (the pose state adds their quaternions).
(_ACCEPTED, _COUNT, _T_PREVIOUS, _T_START, _BAD, _ROOM, _UPPER_SQ, _LOWER_SQ, _DELTA_SQ, _DELTA, _WEIGHT_SQ, _BOUND_SQ,
 _N_DIMS, _ROWS, _SEEN) = range(15)
_HEADER = 15
_FIRST_ROOM = 64  # output rows a stream starts with (a chunk that needs more grows its own buffer)


@numba.njit(cache=True, nogil=True)
def _rows_needed(a, b, step):  # pragma: no cover - compiled
    """More than the outputs of segment ``a -> b`` (both (d,)) can give: outputs on a segment lie on it in order and
    at least ``delta - tolerance`` apart (``step`` is half of delta, below it), plus a match and the held start."""
    length = 0.0
    for m in range(a.shape[0]):
        diff = b[m] - a[m]
        length += diff * diff
    return int(math.sqrt(length) / step) + 3


@numba.njit(cache=True, nogil=True)
def _check_chunk(state, t, x, n_dims):  # pragma: no cover - compiled
    """0 when every sample of the chunk is finite and later than the one before; else the problem, its index in
    ``state[_BAD]``. Changes nothing else."""
    previous = state[_T_PREVIOUS] if state[_ACCEPTED] > 0 else -math.inf
    for i in range(t.shape[0]):
        if not math.isfinite(t[i]):
            state[_BAD] = i
            return _BAD_TIME
        for m in range(n_dims):
            if not math.isfinite(x[i, m]):
                state[_BAD] = i
                return _BAD_VALUE
        if not t[i] > previous:
            state[_BAD] = i
            return _NOT_AFTER
        previous = t[i]
    return 0


@numba.njit(cache=True, nogil=True)
def _position_step(state, time, sample, out_ts, out_x, w):  # pragma: no cover - compiled
    """Sample ``(time, sample)`` (a float, (d,)) into the stream: the outputs it completes go to rows ``w, w + 1, ...`` of ``out_x``
    and of the two halves of ``out_ts`` (times, then arc lengths); returns the next free row.

    The arithmetic is ``_kernel_nd``'s on the segment from the previous sample (``state[_HEADER:]``) to ``x[i]``:
    DELETION by the squared distance summed from 0 (``_kernel_3d``'s ``a * a + b * b + c * c`` is the same sum),
    then INSERTION and MATCH with the segment's sums in the same order.
    """
    n_dims = sample.shape[0]
    capacity = out_x.shape[0]
    previous, current = _HEADER, _HEADER + n_dims
    if state[_ACCEPTED] == 0.0:  # the first sample: output 0, held back until output 1 exists
        for m in range(n_dims):
            state[previous + m] = sample[m]
            state[current + m] = sample[m]
        state[_T_PREVIOUS], state[_T_START], state[_COUNT], state[_ACCEPTED] = time, time, 1.0, 1.0
        return w
    upper_sq, lower_sq, delta_sq, delta = state[_UPPER_SQ], state[_LOWER_SQ], state[_DELTA_SQ], state[_DELTA]
    t_previous = state[_T_PREVIOUS]
    k = int(state[_COUNT])
    total = 0.0
    for m in range(n_dims):
        diff = sample[m] - state[current + m]
        total += diff * diff
    if not total < lower_sq:
        while True:  # INSERTION
            seg_sq, a_dot_seg, a_sq, dist_sq = 0.0, 0.0, 0.0, 0.0
            for m in range(n_dims):
                seg, a = sample[m] - state[previous + m], state[current + m] - state[previous + m]
                seg_sq += seg * seg
                a_dot_seg += a * seg
                a_sq += a * a
                dist_sq += (seg - a) * (seg - a)
            if not (dist_sq > upper_sq and seg_sq > 0.0):
                break
            if k == 1:  # the held start goes out first
                out_ts[w], out_ts[capacity + w] = state[_T_START], 0.0
                for m in range(n_dims):
                    out_x[w, m] = state[current + m]
                w += 1
            u = _insertion_fraction(a_dot_seg, a_sq, seg_sq, 1.0 / seg_sq, delta_sq)
            for m in range(n_dims):
                state[current + m] = state[previous + m] + u * (sample[m] - state[previous + m])
                out_x[w, m] = state[current + m]
            out_ts[w], out_ts[capacity + w] = t_previous + u * (time - t_previous), k * delta
            w += 1
            k += 1
        if lower_sq <= dist_sq <= upper_sq:  # MATCH
            if k == 1:
                out_ts[w], out_ts[capacity + w] = state[_T_START], 0.0
                for m in range(n_dims):
                    out_x[w, m] = state[current + m]
                w += 1
            for m in range(n_dims):
                state[current + m] = sample[m]
                out_x[w, m] = sample[m]
            out_ts[w], out_ts[capacity + w] = time, k * delta
            w += 1
            k += 1
    # else DELETION
    for m in range(n_dims):
        state[previous + m] = sample[m]
    state[_T_PREVIOUS] = time
    state[_COUNT] = k
    state[_ACCEPTED] += 1.0
    return w


@numba.njit(cache=True, nogil=True)
def _push_positions(state, t, x, out_ts, out_x):  # pragma: no cover - compiled
    """A chunk ``t`` (n,), ``x`` (n, d) into the stream: the number of output rows written, or a negative code
    (nothing changed then): a bad sample, or too few rows (how many are needed: ``state[_ROOM]``)."""
    n_dims = x.shape[1]
    problem = _check_chunk(state, t, x, n_dims)
    if problem != 0:
        state[_SEEN] += state[_BAD] + 1
        return problem
    half_step = 0.5 * state[_DELTA]
    needed = 0
    if state[_ACCEPTED] > 0.0:
        needed = _rows_needed(state[_HEADER : _HEADER + n_dims], x[0], half_step)
    for i in range(1, t.shape[0]):
        needed += _rows_needed(x[i - 1], x[i], half_step)
    if needed > out_x.shape[0]:
        state[_ROOM] = needed
        return _NEED_ROOM
    w = 0
    for i in range(t.shape[0]):
        w = _position_step(state, t[i], x[i], out_ts, out_x, w)
    state[_SEEN] += t.shape[0]
    return w


@numba.njit(cache=True, nogil=True)
def _push_one(buffer, t, x):  # pragma: no cover - compiled
    """One sample, ``t`` a float and ``x`` (d,), into a stream whose state and output rows share ``buffer``
    (:class:`SpatialStream`): one array to pass, a third of a call's cost. Returns what :func:`_push_positions`
    returns."""
    n_dims = x.shape[0]
    state = buffer[: _HEADER + 2 * n_dims]
    if n_dims != int(state[_N_DIMS]):  # SpatialStream.push raises the shape error
        return _OTHER_SHAPE
    rows = int(state[_ROWS])
    out_ts = buffer[_HEADER + 2 * n_dims : _HEADER + 2 * n_dims + 2 * rows]
    out_x = buffer[_HEADER + 2 * n_dims + 2 * rows :].reshape((rows, n_dims))
    problem = 0
    if not math.isfinite(t):
        problem = _BAD_TIME
    for m in range(n_dims):
        if problem == 0 and not math.isfinite(x[m]):
            problem = _BAD_VALUE
    if problem == 0 and state[_ACCEPTED] > 0.0 and not t > state[_T_PREVIOUS]:
        problem = _NOT_AFTER
    if problem != 0:
        state[_BAD] = 0
        state[_SEEN] += 1
        return problem
    if state[_ACCEPTED] > 0.0:
        needed = _rows_needed(state[_HEADER : _HEADER + n_dims], x, 0.5 * state[_DELTA])
        if needed > rows:
            state[_ROOM] = needed
            return _NEED_ROOM
    state[_SEEN] += 1
    return _position_step(state, t, x, out_ts, out_x, 0)


@numba.njit(cache=True, nogil=True)
def _start_state(state, delta, tolerance, n_dims, rows):  # pragma: no cover - compiled
    """The constants of a stream, computed as the kernels compute them."""
    state[:] = 0.0
    state[_N_DIMS], state[_ROWS] = n_dims, rows
    state[_UPPER_SQ], state[_LOWER_SQ], state[_DELTA_SQ] = (delta + tolerance) ** 2, (delta - tolerance) ** 2, delta * delta
    state[_DELTA] = delta


def _entry(name: str):
    """The stream's compiled entry point ``name`` (:data:`_KERNELS`): compiled, or loaded from numba's cache, for its
    signature on first use in the process, and called past numba's type dispatch (about 1 us a call with five
    arguments, measured; the stream's methods make the types certain). Each is built on its own first use, in any
    order: a pose stream made first does not leave the position stream's entry points unbuilt."""
    if name not in _ENTRIES:
        kernel, signature = _KERNELS[name]
        _ENTRIES[name] = kernel.compile(signature)
    return _ENTRIES[name]


_VECTOR, _MATRIX = types.Array(types.float64, 1, "C"), types.Array(types.float64, 2, "C")
_ENTRIES: dict = {}


def _refusal(label: str, index: int, problem: int, t) -> DemoError:
    return DemoError(f"stream '{label}': sample {index} (t = {t!r}) refused: {_PROBLEMS[problem]}; the stream goes on "
                     "from the last accepted sample")


class SpatialStream:
    """Spatial sampling of positions as they arrive; the same outputs as :func:`lfd.spatial_sampling`.

    Parameters
    ----------
    n_dims : int
        Dimensions of a position.
    delta : float
        Spatial step, in the unit of the positions.
    tolerance : float, optional
        Match tolerance, ``0 <= tolerance < delta``; default ``delta * 1e-3``.
    label : str
        Names the stream in error messages.

    Notes
    -----
    ``push`` then ``finish`` on every sample of a recording (strictly increasing times) give, concatenated,
    ``spatial_sampling(t, x, delta, tolerance, include_end=True)`` bit for bit. The state and the rows of a single
    push's outputs share one array, ``(15 + 2 n_dims + 64 (2 + n_dims))`` floats.
    """

    def __init__(self, n_dims: int, delta: float, tolerance: float | None = None, label: str = "stream"):
        if int(n_dims) != n_dims or n_dims < 1:
            raise ValueError(f"stream '{label}': n_dims must be a positive integer, got {n_dims!r}")
        self.n_dims, self.label = int(n_dims), label
        self.delta, self.tolerance = _check_step(delta, tolerance)
        self._one, self._chunk = _entry("one"), _entry("chunk")
        n, rows = self.n_dims, _FIRST_ROOM
        self._shape = (n,)
        self._buffer = np.zeros(_HEADER + 2 * n + rows * (2 + n))
        self._state = self._buffer[: _HEADER + 2 * n]
        self._rows = rows
        self._out_ts = self._buffer[_HEADER + 2 * n : _HEADER + 2 * n + 2 * rows]
        self._out_x = self._buffer[_HEADER + 2 * n + 2 * rows :].reshape(rows, n)
        self._empty = SpatialSamples(np.empty(0), np.empty((0, n)), np.empty(0), self.delta)
        for array in (self._empty.t, self._empty.x, self._empty.s):
            array.flags.writeable = False
        self.reset()

    def push(self, t, x) -> SpatialSamples:
        """Add one sample (``t`` a float, ``x`` shape (n_dims,)) or a chunk (``t`` (n,), ``x`` (n, n_dims)).

        Returns
        -------
        SpatialSamples
            The outputs this completes, zero or more, in order (``.s`` counts from the stream's start).

        Raises
        ------
        DemoError
            A sample that is NaN or infinite or not later than the last accepted one, naming its index in the
            stream; nothing changes (a chunk is refused whole).
        """
        if type(x) is np.ndarray and x.dtype is _FLOAT64 and x.ndim == 1:  # numba's entry trusts dtype and ndim
            count = self._one(self._buffer, t, x)  # (and checks the length)
            if count == 0:
                return self._empty
            if count > 0:
                rows = self._rows
                return SpatialSamples(self._out_ts[:count].copy(), self._out_x[:count].copy(),
                                      self._out_ts[rows : rows + count].copy(), self.delta)
            if count not in (_NEED_ROOM, _OTHER_SHAPE):
                raise _refusal(self.label, int(self._state[_SEEN]) - 1, count, t)
        return self._push_chunk(*self._arrays(t, x))

    def _push_chunk(self, t, x) -> SpatialSamples:
        """A chunk (or a single sample that needs more output rows than the shared buffer has)."""
        rows = 0
        while True:  # the first call says how many rows the outputs may need
            out_ts, out_x = np.empty(2 * rows), np.empty((rows, self.n_dims))
            count = self._chunk(self._state, t, x, out_ts, out_x)
            if count != _NEED_ROOM:
                break
            rows = int(self._state[_ROOM])
        if count < 0:
            raise _refusal(self.label, int(self._state[_SEEN]) - 1, count, float(t[int(self._state[_BAD])]))
        return SpatialSamples(out_ts[:count].copy(), out_x[:count].copy(), out_ts[rows : rows + count].copy(),
                              self.delta) if count else self._empty

    def _arrays(self, t, x):
        """``t`` (n,), ``x`` (n, n_dims), float64 C arrays, from one sample or a chunk."""
        single = np.ndim(t) == 0
        t = np.ascontiguousarray(np.atleast_1d(t), dtype=np.float64)
        x = np.ascontiguousarray(x, dtype=np.float64)
        if single and x.shape == self._shape:
            x = x.reshape(1, self.n_dims)
        if t.ndim != 1 or x.shape != (t.shape[0], self.n_dims):
            raise DemoError(f"stream '{self.label}': times of shape {t.shape} and positions of shape {x.shape} at "
                            f"sample {int(self._state[_SEEN])}, expected a float and ({self.n_dims},), or (n,) and "
                            f"(n, {self.n_dims})")
        return t, x

    def finish(self) -> SpatialSamples:
        """The end point, as ``include_end=True`` adds it: the last accepted sample when it lies more than the
        tolerance beyond the last output; nothing before output 1. The stream is unchanged (push goes on)."""
        state, n = self._state, self.n_dims
        if state[_COUNT] < 2:
            return self._empty
        last_x, current = state[_HEADER : _HEADER + n], state[_HEADER + n : _HEADER + 2 * n]
        last = float(np.linalg.norm(last_x - current))  # as spatial.py's _finish computes it
        if not last > self.tolerance:
            return self._empty
        s = (state[_COUNT] - 1.0) * self.delta + last  # the last output's s, k delta, computed as the kernel does
        return SpatialSamples(np.array([state[_T_PREVIOUS]]), last_x[None].copy(), np.array([s]), self.delta)

    def reset(self) -> None:
        """Start a new demonstration (the step and tolerance stay)."""
        _entry("start")(self._state, self.delta, self.tolerance, self.n_dims, self._rows)

    @property
    def n_outputs(self) -> int:
        """Outputs so far, the held start included once the first sample is in."""
        return int(self._state[_COUNT])


@numba.njit(cache=True, nogil=True)
def _check_pose_chunk(state, t, x, q):  # pragma: no cover - compiled
    """:func:`_check_chunk` for poses: also a unit quaternion, tested as the pose kernel's ``_sample_ok`` does."""
    problem = _check_chunk(state, t, x, x.shape[1])
    for i in range(t.shape[0] if problem == 0 else min(int(state[_BAD]), t.shape[0])):
        norm_sq = q[i, 0] * q[i, 0] + q[i, 1] * q[i, 1] + q[i, 2] * q[i, 2] + q[i, 3] * q[i, 3]
        if not _NORM_SQ_LOW <= norm_sq <= _NORM_SQ_HIGH:
            state[_BAD] = i
            return _NOT_UNIT
    return problem


@numba.njit(cache=True, nogil=True)
def _pose_step(state, window_t, window_x, window_q, current_x, current_q, start, end_q, px, pq, out_t, out_x, out_q,
               out_s, w):  # pragma: no cover - compiled
    """The pose kernel's loop body on segment ``window[0] -> window[1]`` (the previous sample and the new one),
    outputs to rows ``w, ...``; returns the next free row. ``start`` holds the held start output (1, 1 + d + 4)."""
    n_dims = window_x.shape[1]
    delta, lam = state[_DELTA], state[_DELTA_SQ]  # (the pose state keeps lam where positions keep delta^2)
    upper_sq, lower_sq = state[_UPPER_SQ], state[_LOWER_SQ]
    k = int(state[_COUNT])
    if _surely_deleted(current_x, current_q, window_x, window_q, 1, state[_WEIGHT_SQ], state[_BOUND_SQ]):
        return w  # DELETION, proven without the arcsine
    dist_sq = _pose_distance_sq(current_x, current_q, window_x, window_q, 1, lam)
    if dist_sq < lower_sq:
        return w  # DELETION by the exact test
    low = 0.0
    omega = 0.0
    if dist_sq > upper_sq:
        flip = 1.0 if (window_q[0, 0] * window_q[1, 0] + window_q[0, 1] * window_q[1, 1]
                       + window_q[0, 2] * window_q[1, 2] + window_q[0, 3] * window_q[1, 3]) >= 0.0 else -1.0
        for m in range(4):
            end_q[0, m] = flip * window_q[1, m]
        omega = 0.5 * _angle(window_q, 0, end_q, 0)
        end_q[0, 4] = 1.0 / math.sin(omega) if omega > 0.0 else 0.0
    if k == 1:  # an output comes (insertion or match): the held start goes out first
        out_t[w], out_s[w] = start[0, 0], 0.0
        for m in range(n_dims):
            out_x[w, m] = start[0, 1 + m]
        for m in range(4):
            out_q[w, m] = start[0, 1 + n_dims + m]
        w += 1
    while dist_sq > upper_sq:  # INSERTION
        u = _pose_insertion_fraction(window_x, window_q, 0, end_q, omega, current_x, current_q, lam, delta, low,
                                     math.sqrt(dist_sq) - delta, px, pq)
        _point(window_x, window_q, 0, end_q, omega, u, px, pq)
        _emit(out_t, out_x, out_q, w, window_t[0] + u * (window_t[1] - window_t[0]), px, pq, 0, current_x,
              current_q)
        out_s[w] = k * delta
        w += 1
        k += 1
        low = u
        dist_sq = _pose_distance_sq(current_x, current_q, window_x, window_q, 1, lam)
    if lower_sq <= dist_sq:  # MATCH
        _emit(out_t, out_x, out_q, w, window_t[1], window_x, window_q, 1, current_x, current_q)
        out_s[w] = k * delta
        w += 1
        k += 1
    state[_COUNT] = k
    return w


@numba.njit(cache=True, nogil=True)
def _push_poses(state, t, x, q, window_t, window_x, window_q, current_x, current_q, start, end_q, px, pq, out_t,
                out_x, out_q, out_s):  # pragma: no cover - compiled
    """A chunk ``t`` (n,), ``x`` (n, d), ``q`` (n, 4) into a pose stream: rows written, or a negative code."""
    n_dims = x.shape[1]
    problem = _check_pose_chunk(state, t, x, q)
    if problem != 0:
        state[_SEEN] += state[_BAD] + 1
        return problem
    half_step, turn = 0.5 * state[_DELTA], state[_DELTA_SQ] * math.pi  # a segment's pose length is below |dp| + turn
    needed = 0
    for i in range(t.shape[0]):
        length = 0.0
        for m in range(n_dims):
            diff = x[i, m] - (x[i - 1, m] if i > 0 else window_x[1, m])
            length += diff * diff
        needed += int((math.sqrt(length) + turn) / half_step) + 3
    if needed > out_t.shape[0]:
        state[_ROOM] = needed
        return _NEED_ROOM
    w = 0
    for i in range(t.shape[0]):
        if state[_ACCEPTED] == 0.0:  # the first sample is output 0, with the pose kernel's sign rule, held back
            current_q[:] = 0.0
            for m in (3, 0, 1, 2):
                if q[i, m] != 0.0:
                    current_q[0, m] = 1.0
                    break
            _emit(np.empty(1), px, pq, 0, t[i], x, q, i, current_x, current_q)  # px, pq: scratch here
            start[0, 0] = t[i]
            for m in range(n_dims):
                start[0, 1 + m] = current_x[m]
            for m in range(4):
                start[0, 1 + n_dims + m] = current_q[0, m]
            state[_COUNT] = 1.0
        else:
            window_t[1] = t[i]
            for m in range(n_dims):
                window_x[1, m] = x[i, m]
            for m in range(4):
                window_q[1, m] = q[i, m]
            w = _pose_step(state, window_t, window_x, window_q, current_x, current_q, start, end_q, px, pq, out_t,
                           out_x, out_q, out_s, w)
        window_t[0] = t[i]  # the new sample becomes the previous one (row 1 keeps it for the next room estimate)
        window_t[1] = t[i]
        for m in range(n_dims):
            window_x[0, m] = x[i, m]
            window_x[1, m] = x[i, m]
        for m in range(4):
            window_q[0, m] = q[i, m]
            window_q[1, m] = q[i, m]
        state[_T_PREVIOUS] = t[i]
        state[_ACCEPTED] += 1.0
    state[_SEEN] += t.shape[0]
    return w


@numba.njit(cache=True, nogil=True)
def _start_pose_state(state, delta, tolerance, lam):  # pragma: no cover - compiled
    """The pose stream's constants, computed as ``_pose_kernel`` computes them."""
    state[:] = 0.0
    state[_UPPER_SQ] = (delta + tolerance) * (delta + tolerance)
    state[_LOWER_SQ] = (delta - tolerance) * (delta - tolerance)
    largest = min((delta - tolerance) / (4.0 * lam), 0.5 * math.pi) if lam > 0.0 else 0.5 * math.pi
    weight = 4.0 * lam * largest / math.sin(largest)
    state[_WEIGHT_SQ], state[_BOUND_SQ] = weight * weight, state[_LOWER_SQ] * (1.0 - 1e-12)
    state[_DELTA], state[_DELTA_SQ] = delta, lam


#: The entry points of :func:`_entry`: name -> (kernel, signature).
_KERNELS = {
    "one": (_push_one, (_VECTOR, types.float64, types.Array(types.float64, 1, "A"))),
    "chunk": (_push_positions, (_VECTOR, _VECTOR, _MATRIX, _VECTOR, _MATRIX)),
    "start": (_start_state, (_VECTOR, types.float64, types.float64, types.int64, types.int64)),
    "pose": (_push_poses, (_VECTOR, _VECTOR, _MATRIX, _MATRIX, _VECTOR, _MATRIX, _MATRIX, _VECTOR, *[_MATRIX] * 5,
                           _VECTOR, _MATRIX, _MATRIX, _VECTOR)),
}


class PoseStream:
    """Pose spatial sampling as samples arrive; the same outputs as :func:`lfd.pose_spatial_sampling`.

    Parameters
    ----------
    n_dims : int
        Dimensions of a position; 0 for orientation alone (``delta`` in radians then).
    delta : float
        Step in the pose distance ``sqrt(|dp|^2 + (lam theta)^2)`` (m), or in ``theta`` (rad) without positions.
    lam : float, optional
        Length scale (m/rad), needed with positions.
    tolerance : float, optional
        Match tolerance, default ``delta * 1e-3``.
    label : str
        Names the stream in error messages.

    Notes
    -----
    Quaternions within 1e-6 of unit are divided by their norm first, by the function the batch uses
    (:func:`lfd.demos.unit_quaternions`), so that the outputs are the batch's bit for bit.
    """

    def __init__(self, n_dims: int, delta: float, lam: float | None = None, tolerance: float | None = None,
                 label: str = "stream"):
        if int(n_dims) != n_dims or n_dims < 0:
            raise ValueError(f"stream '{label}': n_dims must be a non-negative integer, got {n_dims!r}")
        self.n_dims, self.label = int(n_dims), label
        self.delta, self.tolerance = _check_step(delta, tolerance)
        self.lam = _check_lam(lam, self.n_dims > 0, f"stream '{label}'")
        n = self.n_dims
        self._state = np.zeros(_HEADER)
        self._window = np.zeros(2), np.zeros((2, n)), np.zeros((2, 4))
        self._scratch = (np.zeros(n), np.zeros((1, 4)), np.zeros((1, 1 + n + 4)), np.zeros((1, 5)), np.zeros((1, n)),
                         np.zeros((1, 4)))
        self._single = np.zeros(1), np.zeros((1, n)), np.zeros((1, 4))
        self._grow(_FIRST_ROOM)
        self._push = _entry("pose")
        self.reset()

    def _grow(self, rows: int) -> None:
        self._out = np.empty(rows), np.empty((rows, self.n_dims)), np.empty((rows, 4)), np.empty(rows)

    def _outputs(self, count: int) -> PoseSamples:
        out_t, out_x, out_q, out_s = (array[:count].copy() for array in self._out)
        return PoseSamples(t=out_t, x=out_x if self.n_dims else None, q=out_q, s=out_s, delta=self.delta,
                           lam=self.lam)

    def push(self, t, x, q) -> PoseSamples:
        """Add one sample (``t`` a float, ``x`` (n_dims,) or None, ``q`` (4,)) or a chunk (``t`` (n,), ``x``
        (n, n_dims) or None, ``q`` (n, 4), unit quaternions ``(x, y, z, w)``).

        Returns
        -------
        PoseSamples
            The outputs this completes, zero or more.

        Raises
        ------
        DemoError
            A sample with NaN or infinite values, a time not after the last accepted one or a quaternion that is not
            unit, naming its index in the stream; nothing changes (a chunk is refused whole).
        """
        if np.ndim(t) == 0:  # one sample: into the stream's own (1, ...) arrays, no new ones
            single_t, single_x, single_q = self._single
            single_t[0] = t
            if self.n_dims:
                single_x[0] = x
            single_q[0] = q
            t, x, q = single_t, single_x, single_q
        else:
            t = np.ascontiguousarray(t, dtype=np.float64)
            n = t.shape[0] if t.ndim == 1 else -1
            x = np.zeros((n, 0)) if x is None else np.ascontiguousarray(x, dtype=np.float64)
            q = np.ascontiguousarray(q, dtype=np.float64)
            if t.ndim != 1 or x.shape != (n, self.n_dims) or q.shape != (n, 4):
                raise DemoError(f"stream '{self.label}': times {t.shape}, positions {x.shape} and orientations "
                                f"{q.shape} at sample {int(self._state[_SEEN])}, expected (n,), (n, {self.n_dims}) "
                                "and (n, 4)")
        unit = unit_quaternions(q, UNIT_TOLERANCE)  # as check_orientations makes the batch's input unit
        q = unit if unit.shape[0] == q.shape[0] else q
        count = _NEED_ROOM
        while count == _NEED_ROOM:
            count = self._push(self._state, t, x, q, *self._window, *self._scratch, *self._out)
            if count == _NEED_ROOM:
                self._grow(int(self._state[_ROOM]))
        if count < 0:
            raise _refusal(self.label, int(self._state[_SEEN]) - 1, count, float(t[int(self._state[_BAD])]))
        return self._empty if count == 0 else self._outputs(count)

    def finish(self) -> PoseSamples:
        """The end point, as ``include_end=True`` adds it; nothing before output 1. The stream is unchanged."""
        if self._state[_COUNT] < 2:
            return self._empty
        window_t, window_x, window_q = self._window
        current_x, current_q = self._scratch[0], self._scratch[1][0]
        position = window_x[0] if self.n_dims else None
        last = float(pose_distance(position, window_q[0], current_x if self.n_dims else None, current_q, self.lam))
        if not last > self.tolerance:
            return self._empty
        end_q = window_q[0] * (1.0 if window_q[0] @ current_q >= 0.0 else -1.0)
        s = (self._state[_COUNT] - 1.0) * self.delta + last
        return PoseSamples(t=window_t[:1].copy(), x=window_x[:1].copy() if self.n_dims else None, q=end_q[None],
                           s=np.array([s]), delta=self.delta, lam=self.lam)

    def reset(self) -> None:
        """Start a new demonstration."""
        _start_pose_state(self._state, self.delta, self.tolerance, self.lam)
        self._empty = self._outputs(0)

    @property
    def n_outputs(self) -> int:
        """Outputs so far, the held start included once the first sample is in."""
        return int(self._state[_COUNT])
