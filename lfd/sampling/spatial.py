"""Spatial Sampling (SS): re-parametrize a recorded trajectory by arc length (paper Sec. III, Algorithm 1).

Starting from the first sample, SS walks the linear interpolation of the recording and emits a point every time the
chord distance from the last emitted point reaches ``delta``. With ``c`` the last output and ``j`` the current
segment ``x[j] -> x[j+1]``:

* INSERTION, ``|x[j+1] - c| > delta + tolerance``: emit the forward intersection of the sphere ``|p - c| = delta``
  with the segment, its time linear on the segment; ``j`` stays (one long segment may hold several outputs).
* MATCH, ``delta - tolerance <= |x[j+1] - c| <= delta + tolerance``: emit the raw sample ``x[j+1]``; ``j += 1``.
* DELETION, ``|x[j+1] - c| < delta - tolerance``: skip the sample; ``j += 1``. Pauses vanish here.

Outputs are ``delta +- tolerance`` apart, lie on the input polyline, have non-decreasing times, and ``s_k = k delta``.
Replaying the same path with another timing law, pauses included, gives the same output: timing is gone.

The kernel is compiled with numba and reads the data once: it checks every sample in the same pass (finite values,
non-decreasing times; a problem returns a code, and :func:`lfd.demos.check_samples` writes the message that names the
demo), writes ``x`` into one buffer and ``t`` then ``s`` into another, allocated once (room for ``min(n + 1, 1024)``
points, doubled and resumed when full), and returns views of them. The single call keeps the GIL (releasing it costs
0.6 us, 3 % of a recording); threads are the batch's. Three dimensions, the robot's case, run a form that keeps the last
output in registers; other dimensions a form that keeps it in an array (the same arithmetic in the same order, so the
same bits). :func:`spatial_sampling_batch` runs many ragged demonstrations in one parallel call. Pose paths
(orientation, or position and orientation) are sampled by :mod:`lfd.sampling.pose` with the same checks; the steps
both kernels run (the step check, the sample tests, the insertion's intersection) are in :mod:`lfd.sampling._kernel`,
and a :class:`lfd.DemoSet` is sampled by :func:`lfd.sampling.sets.sample_set`.

The authors' Python script tests "is ``|a|`` zero" with an absolute tolerance of 1e-3 in data units, which
breaks insertion for metre data at ``delta <= 1e-3``; here no such test exists: the intersection formula holds for
any ``a`` and only a zero-length segment (which cannot reach the insertion branch) is guarded.

References
----------
Braglia, G., Tebaldi, D., Lazzaretti, A. E., Biagiotti, L. (2025). Arc-Length-Based Warping for Robot Skill
Synthesis from Multiple Demonstrations. IROS 2025.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numba
import numpy as np
from numba import types

from lfd.demos import DemoError, check_samples
from lfd.sampling._kernel import (
    _FIRST_CAPACITY,
    _INVALID,
    _OVERFLOW,
    _address,
    _as_pointer,
    _check_step,
    _distance_sq,
    _insertion_fraction,
    _not_finite,
)

__all__ = [
    "SpatialSamples",
    "spatial_sampling",
    "spatial_sampling_batch",
]


@dataclass(eq=False, slots=True)
class SpatialSamples:
    """The output of spatial sampling.

    Attributes
    ----------
    t : array, shape (n_out,)
        Time of each output point on the original recording, non-decreasing.
    x : array, shape (n_out, n_dims)
        The points, ``delta`` apart along the path.
    s : array, shape (n_out,)
        Arc length of each point, ``k * delta`` (the optional end point adds its own partial step).
    delta : float
        The step used.
    """

    t: np.ndarray
    x: np.ndarray
    s: np.ndarray
    delta: float

    def __len__(self) -> int:
        return self.x.shape[0]


_FLOAT64 = np.dtype(np.float64)


@numba.njit(cache=True, nogil=True, inline="always")
def _start(t, x, out_t, out_s, out_x):  # pragma: no cover - compiled
    """Write the first sample as output 0; whether the first and the last samples are finite (the fast paths prove
    the ones between, see :func:`_not_finite`)."""
    if _not_finite(t, x, 0) or _not_finite(t, x, x.shape[0] - 1):
        return False
    for m in range(x.shape[1]):
        out_x[0, m] = x[0, m]
    out_t[0] = t[0]
    out_s[0] = 0.0
    return True


@numba.njit(cache=True, nogil=True)
def _kernel_3d(t, x, delta, tolerance, out_t, out_s, out_x, j, k):  # pragma: no cover - compiled
    """:func:`_spatial_sampling_kernel` for three dimensions once output ``k - 1`` is written (``k >= 1``), the last
    output held in registers (``c0, c1, c2``)."""
    n_samples = x.shape[0]
    j, k = max(j, 0), max(k, 1)  # provably in range: numba then compiles out the negative-index wrap-around
    upper_sq, lower_sq, delta_sq = (delta + tolerance) ** 2, (delta - tolerance) ** 2, delta * delta
    c0, c1, c2 = out_x[k - 1, 0], out_x[k - 1, 1], out_x[k - 1, 2]
    while True:  # segment x[j] -> x[j+1]; sample j + 1 is read and checked once, by the fast path or here
        # DELETION, the common case on dense recordings: one branch a sample (``&``, not ``and``), times checked too
        while j < n_samples - 1:
            a, b, c = x[j + 1, 0] - c0, x[j + 1, 1] - c1, x[j + 1, 2] - c2
            if not ((a * a + b * b + c * c < lower_sq) & (t[j + 1] >= t[j])):
                break
            j += 1
        if j >= n_samples - 1:
            break
        p0, p1, p2 = x[j, 0], x[j, 1], x[j, 2]
        s0, s1, s2 = x[j + 1, 0] - p0, x[j + 1, 1] - p1, x[j + 1, 2] - p2
        # x[j] is finite (checked as a sample before), so x[j+1] is exactly when the step is (v * 0 is NaN for
        # NaN and inf alone, the test of _not_finite on values already in registers)
        if s0 * 0.0 + s1 * 0.0 + s2 * 0.0 != 0.0 or not t[j + 1] >= t[j]:
            return _INVALID, j
        seg_sq = s0 * s0 + s1 * s1 + s2 * s2
        inv_seg_sq = 1.0 / seg_sq if seg_sq > 0.0 else 0.0
        while True:  # INSERTION while x[j+1] is beyond delta: the point of the segment delta from c; j stays
            # everything from c and the segment alone, so that a resumed call computes the same bits
            a0, a1, a2 = c0 - p0, c1 - p1, c2 - p2
            e0, e1, e2 = s0 - a0, s1 - a1, s2 - a2  # x[j+1] - c
            dist_sq = e0 * e0 + e1 * e1 + e2 * e2
            # a zero-length segment cannot need one (its end is no farther than c's own segment allows)
            if not (dist_sq > upper_sq and seg_sq > 0.0):
                break
            if k == out_t.shape[0]:
                return _OVERFLOW, j
            u = _insertion_fraction(
                a0 * s0 + a1 * s1 + a2 * s2, a0 * a0 + a1 * a1 + a2 * a2, seg_sq, inv_seg_sq, delta_sq
            )
            c0, c1, c2 = p0 + u * s0, p1 + u * s1, p2 + u * s2
            out_x[k, 0], out_x[k, 1], out_x[k, 2] = c0, c1, c2
            out_t[k] = t[j] + u * (t[j + 1] - t[j])
            out_s[k] = k * delta
            k += 1
        if lower_sq <= dist_sq <= upper_sq:  # MATCH: the raw sample is the next output
            if k == out_t.shape[0]:
                return _OVERFLOW, j
            c0, c1, c2 = x[j + 1, 0], x[j + 1, 1], x[j + 1, 2]
            out_x[k, 0], out_x[k, 1], out_x[k, 2] = c0, c1, c2
            out_t[k] = t[j + 1]
            out_s[k] = k * delta
            k += 1
        j += 1  # else DELETION
    return k, j


@numba.njit(cache=True, nogil=True)
def _kernel_nd(t, x, delta, tolerance, out_t, out_s, out_x, j, k):  # pragma: no cover - compiled
    """:func:`_spatial_sampling_kernel` for any number of dimensions once output ``k - 1`` is written, the last output
    in a small array."""
    n_samples, n_dims = x.shape
    j, k = max(j, 0), max(k, 1)  # provably in range: numba then compiles out the negative-index wrap-around
    upper_sq, lower_sq, delta_sq = (delta + tolerance) ** 2, (delta - tolerance) ** 2, delta * delta
    current = np.empty(n_dims)
    for m in range(n_dims):
        current[m] = out_x[k - 1, m]
    while True:
        while j < n_samples - 1 and (_distance_sq(x, j + 1, current) < lower_sq) & (t[j + 1] >= t[j]):
            j += 1  # DELETION
        if j >= n_samples - 1:
            break
        if _not_finite(t, x, j + 1) or not t[j + 1] >= t[j]:
            return _INVALID, j
        while True:  # INSERTION, as in _kernel_3d
            seg_sq, a_dot_seg, a_sq, dist_sq = 0.0, 0.0, 0.0, 0.0
            for m in range(n_dims):
                seg, a = x[j + 1, m] - x[j, m], current[m] - x[j, m]
                seg_sq += seg * seg
                a_dot_seg += a * seg
                a_sq += a * a
                dist_sq += (seg - a) * (seg - a)
            if not (dist_sq > upper_sq and seg_sq > 0.0):
                break
            if k == out_t.shape[0]:
                return _OVERFLOW, j
            u = _insertion_fraction(a_dot_seg, a_sq, seg_sq, 1.0 / seg_sq, delta_sq)
            for m in range(n_dims):
                current[m] = x[j, m] + u * (x[j + 1, m] - x[j, m])
                out_x[k, m] = current[m]
            out_t[k] = t[j] + u * (t[j + 1] - t[j])
            out_s[k] = k * delta
            k += 1
        if lower_sq <= dist_sq <= upper_sq:  # MATCH
            if k == out_t.shape[0]:
                return _OVERFLOW, j
            for m in range(n_dims):
                current[m] = x[j + 1, m]
                out_x[k, m] = current[m]
            out_t[k] = t[j + 1]
            out_s[k] = k * delta
            k += 1
        j += 1  # else DELETION
    return k, j


@numba.njit(cache=True)  # keeps the GIL: releasing it costs 0.6 us a call (3 % of a recording); threads: the batch
def _spatial_sampling_kernel(t, x, delta, tolerance, out_ts, out_x, j, k):  # pragma: no cover - compiled
    """One pass of Algorithm 1 that also checks every sample, writing the outputs' x into ``out_x`` (room for
    ``capacity`` rows) and their t then their s into ``out_ts`` (``2 capacity`` values, one allocation for both:
    :func:`_outputs`).

    It starts at segment ``j`` with ``k`` outputs already written (``k = 0``: from the first sample) and returns the
    number of outputs and ``j``; when the arrays are full it returns :data:`_OVERFLOW` and the segment to resume from
    with larger arrays (the last output is the state), and :data:`_INVALID` at the first bad sample or when the
    shapes do not fit (lengths differ, fewer than 2 samples, no dimension). Three
    dimensions run a form with the point in registers (1.3x faster on AutoLab); the two forms compute the same bits
    (tested: a constant fourth coordinate changes nothing).
    """
    capacity = out_x.shape[0]
    out_t, out_s = out_ts[:capacity], out_ts[capacity : 2 * capacity]
    if t.shape[0] != x.shape[0] or x.shape[0] < 2 or x.shape[1] == 0:  # check_samples says which
        return _INVALID, j
    if k == 0:
        if not _start(t, x, out_t, out_s, out_x):
            return _INVALID, j
        k = 1
    if x.shape[1] == 3:
        return _kernel_3d(t, x, delta, tolerance, out_t, out_s, out_x, j, k)
    return _kernel_nd(t, x, delta, tolerance, out_t, out_s, out_x, j, k)


_PASS = None  # _spatial_sampling_kernel past numba's dispatcher, from the first call on: see _compiled_pass


def _compiled_pass():
    """:func:`_spatial_sampling_kernel` for float64 C arrays, to be called past numba's dispatcher: typing its eight
    arguments costs 1.2 us a call there (measured, 4 % of a recording at 1 mm), and :func:`spatial_sampling` has made
    the types certain (float64 and C-contiguous, ``t`` 1-D and ``x`` 2-D, ``delta`` and ``tolerance`` floats; read-only
    or unaligned arrays read the same). Compiled, or loaded from numba's cache, at the first call, and kept."""
    global _PASS
    vector, matrix = types.Array(types.float64, 1, "C"), types.Array(types.float64, 2, "C")
    _PASS = _spatial_sampling_kernel.compile((vector, matrix, types.float64, types.float64, vector, matrix, types.int64, types.int64))
    return _PASS


@numba.njit(cache=True, nogil=True)
def _polyline_length(x):  # pragma: no cover - compiled
    total = 0.0
    for i in range(x.shape[0] - 1):
        step = 0.0
        for m in range(x.shape[1]):
            diff = x[i + 1, m] - x[i, m]
            step += diff * diff
        total += math.sqrt(step)
    return total


@numba.njit(cache=True, parallel=True)
def _batch_kernel(  # pragma: no cover - compiled
    t_addresses, x_addresses, lengths, n_dims, out_offsets, delta, tolerance, counts
):
    # The recordings stay where the caller keeps them (C-contiguous float64, alive for the call): no copy of them.
    # ``counts`` comes in as zeros, the start state (j, k) of each recording: a literal 0 there lets LLVM specialize
    # the inlined kernel into code 1.4x slower (measured), a value read from memory does not.
    # Each recording's window: room for min(n + 1, 1024) outputs. Allocated here, not by numpy, which madvises huge
    # pages for buffers this large (their faults came back on every call in bench_spatial_sampling.py's process).
    out_ts, out_x = np.empty(2 * out_offsets[-1]), np.empty((out_offsets[-1], n_dims))
    for i in numba.prange(lengths.shape[0]):
        t = numba.carray(_as_pointer(t_addresses[i]), (lengths[i],))
        x = numba.carray(_as_pointer(x_addresses[i]), (lengths[i], n_dims))
        start = counts[i]
        first, end = out_offsets[i], out_offsets[i + 1]
        counts[i] = _spatial_sampling_kernel(
            t, x, delta, tolerance, out_ts[2 * first : 2 * end], out_x[first:end], start, start
        )[0]
    # The outputs, packed: recording i's count t then count s from 2 starts[i] in ``packed_ts``, its x from row
    # starts[i] of ``packed_x`` (a recording that failed or outgrew its window has none here).
    starts = np.zeros(lengths.shape[0] + 1, dtype=np.int64)
    for i in range(lengths.shape[0]):
        starts[i + 1] = starts[i] + max(counts[i], 0)
    packed_ts, packed_x = np.empty(2 * starts[-1]), np.empty((starts[-1], n_dims))
    for i in numba.prange(lengths.shape[0]):
        first, capacity, start, count = out_offsets[i], out_offsets[i + 1] - out_offsets[i], starts[i], counts[i]
        for k in range(count):
            packed_ts[2 * start + k] = out_ts[2 * first + k]
            packed_ts[2 * start + count + k] = out_ts[2 * first + capacity + k]
            for m in range(n_dims):
                packed_x[start + k, m] = out_x[first + k, m]
    return packed_ts, packed_x, starts


def _outputs(out_ts, out_x, count):
    """The first ``count`` outputs' t, s and x in a kernel's buffers (views)."""
    capacity = out_x.shape[0]
    return out_ts[:count], out_ts[capacity : capacity + count], out_x[:count]


def _grown(out_ts, out_x):
    """A kernel's buffers with twice the room, the outputs they hold in place."""
    capacity = out_x.shape[0]
    grown = np.empty(4 * capacity), np.empty((2 * capacity, out_x.shape[1]))
    for new, old in zip(_outputs(*grown, capacity), _outputs(out_ts, out_x, capacity), strict=True):
        new[:] = old
    return grown


def _finish(t, x, out_ts, out_x, count, j, delta, tolerance, include_end, label) -> SpatialSamples:
    """The rest of :func:`spatial_sampling` after a first pass returned ``count`` and ``j``: the buffers doubled and
    the kernel resumed while they are full, the message of :func:`check_samples` for a bad sample, the error for a
    path shorter than delta, the end point."""
    while count == _OVERFLOW:  # resumed at segment j after the outputs so far
        filled = out_x.shape[0]
        out_ts, out_x = _grown(out_ts, out_x)
        count, j = (_PASS or _compiled_pass())(t, x, delta, tolerance, out_ts, out_x, j, filled)
    if count == _INVALID:
        check_samples(t, x, label)  # raises the message for what the kernel found
        raise RuntimeError(f"demo '{label}': the kernel refused a sample check_samples accepts; please report this")  # pragma: no cover
    if count < 2:
        raise DemoError(
            f"demo '{label}': the path ({_polyline_length(x):.6g} long, farthest point "
            f"{np.linalg.norm(x - x[0], axis=1).max():.6g} from the start) is shorter than delta = {delta:g}; "
            "spatial sampling would return the start point alone"
        )
    out_t, out_s, out_x = _outputs(out_ts, out_x, count)
    if include_end:
        last = float(np.linalg.norm(x[-1] - out_x[-1]))
        if last > tolerance:
            out_t = np.append(out_t, t[-1])
            out_x = np.vstack([out_x, x[-1]])
            out_s = np.append(out_s, out_s[-1] + last)
    return SpatialSamples(out_t, out_x, out_s, delta)


def spatial_sampling(
    t: np.ndarray,
    x: np.ndarray,
    delta: float,
    tolerance: float | None = None,
    include_end: bool = False,
    label: str = "demo",
) -> SpatialSamples:
    """Re-sample a recording at a constant spatial step ``delta`` (Algorithm 1).

    Parameters
    ----------
    t : array, shape (n_samples,)
        Sample times, non-decreasing (seconds).
    x : array, shape (n_samples, n_dims)
        Positions (a 1-D array is one dimension).
    delta : float
        Spatial step, in the unit of ``x`` (m for AutoLab, unit box for scaled LASA).
    tolerance : float, optional
        Match tolerance ``gamma`` in the unit of ``x``, ``0 <= gamma < delta``; default ``delta * 1e-3``.
    include_end : bool
        Append the last sample after the trailing partial step (its ``s`` is the last ``s`` plus that step).
    label : str
        Names the demonstration in error messages.

    Returns
    -------
    SpatialSamples
        ``.t`` (K,), ``.x`` (K, n_dims), ``.s`` (K,) with ``s_k = k * delta``.

    Raises
    ------
    DemoError
        Bad input (NaN, fewer than 2 samples, decreasing times, mismatched lengths) or a path shorter than ``delta``.
    ValueError
        ``delta`` not positive and finite, or ``tolerance`` outside ``[0, delta)``.
    """
    # The common case runs here, inline (a helper call costs 1 us): the Python around the compiled pass is a fifth of
    # SS's time at 1 mm
    delta, tolerance = _check_step(delta, tolerance)
    t, x = np.ascontiguousarray(t, _FLOAT64), np.ascontiguousarray(x, _FLOAT64)  # (a dtype, not np.float64: 0.1 us)
    if t.ndim != 1 or x.ndim != 2:  # a 1-D x is one column; check_samples refuses the other shapes
        t, x = check_samples(t, x, label, scan=False)
    n_samples, n_dims = x.shape
    capacity = n_samples + 1 if n_samples < _FIRST_CAPACITY else _FIRST_CAPACITY
    out_ts, out_x = np.empty(2 * capacity), np.empty((capacity, n_dims))
    count, j = (_PASS or _compiled_pass())(t, x, delta, tolerance, out_ts, out_x, 0, 0)  # checks lengths and values
    if count < 2 or include_end:  # full buffers, a bad sample, a path shorter than delta, the end point
        return _finish(t, x, out_ts, out_x, count, j, delta, tolerance, include_end, label)
    return SpatialSamples(out_ts[:count], out_x[:count], out_ts[capacity : capacity + count], delta)


def spatial_sampling_batch(
    ts: Sequence[np.ndarray],
    xs: Sequence[np.ndarray],
    delta: float,
    tolerance: float | None = None,
    include_end: bool = False,
    labels: Sequence[str] | None = None,
) -> list[SpatialSamples]:
    """Spatial sampling of many ragged recordings in one compiled call, in parallel over recordings.

    Parameters
    ----------
    ts : sequence of arrays, each shape (n_samples_i,)
    xs : sequence of arrays, each shape (n_samples_i, n_dims)
        All recordings share ``n_dims``.
    delta, tolerance, include_end
        As in :func:`spatial_sampling`.
    labels : sequence of str, optional
        Names of the recordings for error messages (default ``"0"``, ``"1"``, ...).

    Returns
    -------
    list of SpatialSamples
        One per recording, equal to :func:`spatial_sampling` on each, their arrays views of one packed buffer of all
        the batch's outputs (40 bytes an output in 3-D). The number of threads is numba's (``NUMBA_NUM_THREADS`` or
        :func:`numba.set_num_threads`).
    """
    delta, tolerance = _check_step(delta, tolerance)
    ts, xs = list(ts), list(xs)
    if len(ts) != len(xs):
        raise ValueError(f"spatial_sampling_batch: {len(ts)} time arrays but {len(xs)} position arrays")
    if not xs:
        return []
    labels = [str(i) for i in range(len(xs))] if labels is None else list(labels)
    checked = [check_samples(t, x, label, scan=False) for t, x, label in zip(ts, xs, labels, strict=True)]
    dims = {x.shape[1] for _, x in checked}
    if len(dims) > 1:
        first = checked[0][1].shape[1]
        other = next(i for i, (_, x) in enumerate(checked) if x.shape[1] != first)
        raise DemoError(
            f"demo '{labels[other]}': {checked[other][1].shape[1]} dimensions, but demo '{labels[0]}' has {first}"
        )
    n_dims = checked[0][1].shape[1]
    lengths = np.array([x.shape[0] for _, x in checked], dtype=np.int64)
    t_addresses = np.array([_address(t) for t, _ in checked], dtype=np.intp)
    x_addresses = np.array([_address(x) for _, x in checked], dtype=np.intp)
    out_offsets = np.concatenate([[0], np.cumsum(np.minimum(lengths + 1, _FIRST_CAPACITY))]).astype(np.int64)
    counts = np.zeros(len(checked), dtype=np.int64)
    packed_ts, packed_x, starts = _batch_kernel(
        t_addresses, x_addresses, lengths, n_dims, out_offsets, delta, tolerance, counts
    )
    results = []  # views of the packed outputs; the windows go with this call
    for (t, x), label, count, start in zip(checked, labels, counts.tolist(), starts[:-1].tolist(), strict=True):
        if count < 0:  # a bad sample (raises its message), or more outputs than its window (runs alone, growing)
            results.append(spatial_sampling(t, x, delta, tolerance, include_end, label))
        elif count < 2 or include_end:  # a buffer with room for count: the short path's error, the end point
            block = packed_ts[2 * start : 2 * (start + count)], packed_x[start : start + count]
            results.append(_finish(t, x, *block, count, 0, delta, tolerance, include_end, label))
        else:
            t_and_s = packed_ts[2 * start : 2 * (start + count)]
            results.append(SpatialSamples(t_and_s[:count], packed_x[start : start + count], t_and_s[count:], delta))
    return results
