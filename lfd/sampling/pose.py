"""Spatial sampling of orientation and pose paths: Algorithm 1 on SO(3) and SE(3) (the paper's future work).

Quaternions are unit and scalar last, ``(x, y, z, w)``: scipy's order (``scipy.spatial.transform.Rotation.from_quat``),
the one order lfd uses everywhere. ``q`` and ``-q`` are the same rotation, and nothing here depends on the sign.

The distance between poses ``(p1, q1)`` and ``(p2, q2)`` is

    d = sqrt(|p1 - p2|^2 + (lam * theta)^2),    theta = 2 acos(|<q1, q2>|),

``theta`` the geodesic rotation angle (rad) and ``lam`` (m/rad) a length scale the user chooses. Without positions,
``d = theta``: orientation-only SS, ``delta`` in radians. ``theta`` is computed as ``4 asin(|q1 - s q2| / 2)`` with
``s`` the sign of ``<q1, q2>``, the same angle without the digits ``acos`` loses near 0.

On segment ``j`` the recording is ``P(u) = (x_j + u (x_{j+1} - x_j), slerp(q_j, q_{j+1}; u))``, ``u`` in [0, 1], the
slerp on the shorter arc: positions linear and orientation at constant angular rate, one shared fraction ``u``. That
is a geodesic of R^3 x SO(3) under ``d``, along which ``d`` grows linearly in ``u``; the pose arc length of a
recording is the sum of its segments' ``d`` (:func:`pose_arc_length`). With ``c`` the last output, Algorithm 1's three
cases read:

* INSERTION, ``d(c, P(1)) > delta + tolerance``: emit the point of the segment at distance ``delta`` from ``c``,
  found by a bracketed root search (Illinois false position) on ``u`` from ``c``'s own fraction on the segment (0 when
  ``c`` lies before it) to 1; its time is linear in ``u``; ``j`` stays.
* MATCH, ``|d(c, P(1)) - delta| <= tolerance``: emit the sample ``j + 1``; ``j += 1``.
* DELETION, ``d(c, P(1)) < delta - tolerance``: skip the sample; ``j += 1``. Pauses vanish here.

Like Algorithm 1, SS decides on samples. Replaying a recording with pauses, new times or other quaternion signs gives
the same output for any step. Samples added on its segments (the same path, sampled more densely) change nothing while
a step weighs less than a quarter turn, ``delta + tolerance < lam pi / 2`` (``< pi / 2`` rad without positions): a
segment that SS deletes or matches has both ends within ``delta + tolerance`` of ``c``, and then its slerp stays in the
hemisphere of ``c``, where the angle to ``c`` is convex along a geodesic; so is ``d``, and no point of the segment lies
farther from ``c`` than its ends (the insertion's root is likewise the only one). Beyond a quarter turn a segment whose
slerp passes near the half turn from ``c`` can lie farther than ``delta`` from ``c`` between two samples within it; SS
does not see that, and its output depends on where the recording has samples (tested on both sides in
tests/test_pose_sampling.py). Positions alone have no such limit: their distance is convex along any segment.

Outputs are ``delta +- tolerance`` apart in ``d``, lie on the segment geodesics, and ``s_k = k delta``. Output
quaternions are sign-continuous: the first has its first non-zero component of ``(w, x, y, z)`` positive, each next
one lies on the hemisphere of the one before.

The kernel checks every sample (finite values, non-decreasing times, unit quaternions) in its one pass and is compiled
with numba; :func:`pose_spatial_sampling_batch` runs many ragged recordings in one parallel call. Its steps (the
distance ``d``, the deletion test, ``P(u)``, the insertion's root search, the output's sign) are in
:mod:`lfd.sampling._kernel`, where :class:`lfd.online.PoseStream` reads them too.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numba
import numpy as np

from lfd.demos import DemoError, check_orientations, check_samples
from lfd.sampling._kernel import (
    _FIRST_CAPACITY,
    _INVALID,
    _NORM_SQ_HIGH,
    _NORM_SQ_LOW,
    _OVERFLOW,
    _address,
    _angle,
    _as_pointer,
    _check_lam,
    _check_step,
    _emit,
    _not_finite,
    _point,
    _pose_distance_sq,
    _pose_insertion_fraction,
    _surely_deleted,
)

__all__ = [
    "PoseSamples",
    "pose_arc_length",
    "pose_distance",
    "pose_spatial_sampling",
    "pose_spatial_sampling_batch",
    "rotation_angle",
]

@dataclass(frozen=True, eq=False)
class PoseSamples:
    """The output of pose spatial sampling.

    Attributes
    ----------
    t : array, shape (n_out,)
        Time of each output point on the original recording, non-decreasing (s).
    x : array, shape (n_out, n_dims) or None
        Positions, None for orientation-only sampling.
    q : array, shape (n_out, 4)
        Orientations, unit quaternions ``(x, y, z, w)``, sign-continuous.
    s : array, shape (n_out,)
        Pose arc length of each point, ``k * delta`` (the optional end point adds its own partial step).
    delta : float
        The step, in ``d``'s unit (m with positions, rad without).
    lam : float
        The length scale used (m/rad); 1.0 for orientation-only sampling.
    """

    t: np.ndarray
    x: np.ndarray | None
    q: np.ndarray
    s: np.ndarray
    delta: float
    lam: float

    def __len__(self) -> int:
        return self.q.shape[0]


def rotation_angle(q1: np.ndarray, q2: np.ndarray) -> np.ndarray:
    """Geodesic angle between rotations, ``2 acos(|<q1, q2>|)`` (rad, in [0, pi]), for any sign of either.

    Parameters
    ----------
    q1, q2 : array, shape (..., 4)
        Unit quaternions ``(x, y, z, w)``; they broadcast.
    """
    q1, q2 = np.asarray(q1, dtype=np.float64), np.asarray(q2, dtype=np.float64)
    sign = np.where((q1 * q2).sum(axis=-1) < 0.0, -1.0, 1.0)[..., None]
    half_chord = 0.5 * np.linalg.norm(q1 - sign * q2, axis=-1)
    return 4.0 * np.arcsin(np.minimum(half_chord, 1.0))


def pose_distance(x1, q1, x2, q2, lam: float) -> np.ndarray:
    """``sqrt(|x1 - x2|^2 + (lam * theta)^2)``; positions None gives ``theta`` alone (rad).

    Parameters
    ----------
    x1, x2 : array, shape (..., n_dims), or None
        Positions (m).
    q1, q2 : array, shape (..., 4)
        Unit quaternions ``(x, y, z, w)``.
    lam : float
        Length scale (m/rad).
    """
    angle = rotation_angle(q1, q2)
    if x1 is None:
        return angle
    offset = np.asarray(x1, dtype=np.float64) - np.asarray(x2, dtype=np.float64)
    return np.sqrt((offset**2).sum(axis=-1) + (lam * angle) ** 2)


def pose_arc_length(x: np.ndarray | None, q: np.ndarray, lam: float) -> np.ndarray:
    """Cumulative pose arc length of a recording's geodesic segments, shape (n_samples,), from 0.

    Parameters
    ----------
    x : array, shape (n_samples, n_dims), or None
        Positions (m); None for the orientation path alone (rad).
    q : array, shape (n_samples, 4)
        Unit quaternions ``(x, y, z, w)``.
    lam : float
        Length scale (m/rad).
    """
    steps = pose_distance(None if x is None else x[1:], q[1:], None if x is None else x[:-1], q[:-1], lam)
    return np.concatenate([[0.0], np.cumsum(steps)])


@numba.njit(cache=True, nogil=True)
def _sample_ok(t, x, q, i):  # pragma: no cover - compiled
    """``t[i]`` and ``x[i]`` finite and ``q[i]`` unit (NaN and inf fail that too); the kernel compares the times."""
    norm_sq = q[i, 0] * q[i, 0] + q[i, 1] * q[i, 1] + q[i, 2] * q[i, 2] + q[i, 3] * q[i, 3]
    return _NORM_SQ_LOW <= norm_sq <= _NORM_SQ_HIGH and not _not_finite(t, x, i)


@numba.njit(cache=True, nogil=True)
def _pose_kernel(t, x, q, delta, tolerance, lam, out_t, out_x, out_q):  # pragma: no cover - compiled
    """One pass of Algorithm 1 under the pose distance that also checks every sample.

    Writes into ``out_t`` / ``out_x`` / ``out_q``; returns the number of outputs, ``_OVERFLOW`` when they are full,
    or ``_INVALID`` at the first bad sample.
    """
    n_samples, n_dims = t.shape[0], x.shape[1]
    upper_sq = (delta + tolerance) * (delta + tolerance)
    lower_sq = (delta - tolerance) * (delta - tolerance)
    # asin(h) at the largest half chord h a deleted sample can have, and the arcsine's slope bound up to it
    largest = min((delta - tolerance) / (4.0 * lam), 0.5 * math.pi) if lam > 0.0 else 0.5 * math.pi
    weight = 4.0 * lam * largest / math.sin(largest)
    weight_sq, bound_sq = weight * weight, lower_sq * (1.0 - 1e-12)
    if not _sample_ok(t, x, q, 0):
        return _INVALID
    cx, cq, end_q = np.empty(n_dims), np.empty((1, 4)), np.empty((1, 5))
    px, pq = np.empty((1, n_dims)), np.empty((1, 4))
    # the first output's sign: its first non-zero component of (w, x, y, z) positive (the hemisphere of that axis)
    cq[:] = 0.0
    for m in (3, 0, 1, 2):
        if q[0, m] != 0.0:
            cq[0, m] = 1.0
            break
    _emit(out_t, out_x, out_q, 0, t[0], x, q, 0, cx, cq)
    k = 1
    for j in range(n_samples - 1):  # segment j -> j + 1; sample j + 1 is read and checked here, once
        if not (_sample_ok(t, x, q, j + 1) and t[j + 1] >= t[j]):
            return _INVALID
        if _surely_deleted(cx, cq, x, q, j + 1, weight_sq, bound_sq):
            continue  # DELETION, the common case on dense recordings, proven without the arcsine
        dist_sq = _pose_distance_sq(cx, cq, x, q, j + 1, lam)
        if dist_sq < lower_sq:
            continue  # DELETION of a sample near the bound, by the exact test
        low = 0.0  # c's fraction on this segment once an insertion has put it there
        if dist_sq > upper_sq:
            flip = 1.0 if q[j, 0] * q[j + 1, 0] + q[j, 1] * q[j + 1, 1] + q[j, 2] * q[j + 1, 2] + q[j, 3] * q[j + 1, 3] >= 0.0 else -1.0
            for m in range(4):
                end_q[0, m] = flip * q[j + 1, m]
            omega = 0.5 * _angle(q, j, end_q, 0)  # the quaternions' angle is half the rotation's
            end_q[0, 4] = 1.0 / math.sin(omega) if omega > 0.0 else 0.0
        while dist_sq > upper_sq:
            # INSERTION: the point of the segment at distance delta; j stays
            if k == out_t.shape[0]:
                return _OVERFLOW
            u = _pose_insertion_fraction(x, q, j, end_q, omega, cx, cq, lam, delta, low, math.sqrt(dist_sq) - delta, px, pq)
            _point(x, q, j, end_q, omega, u, px, pq)
            _emit(out_t, out_x, out_q, k, t[j] + u * (t[j + 1] - t[j]), px, pq, 0, cx, cq)
            k += 1
            low = u
            dist_sq = _pose_distance_sq(cx, cq, x, q, j + 1, lam)
        if lower_sq <= dist_sq:
            # MATCH: the raw sample is the next output
            if k == out_t.shape[0]:
                return _OVERFLOW
            _emit(out_t, out_x, out_q, k, t[j + 1], x, q, j + 1, cx, cq)
            k += 1
        # else DELETION
    return k


@numba.njit(cache=True, parallel=True)
def _pose_batch_kernel(  # pragma: no cover - compiled
    t_addresses, x_addresses, q_addresses, lengths, n_dims, out_offsets, delta, tolerance, lam, out_t, out_x, out_q,
    counts,
):
    # the recordings stay where the caller keeps them (C-contiguous float64, alive for the call): no packing copy
    for i in numba.prange(lengths.shape[0]):
        t = numba.carray(_as_pointer(t_addresses[i]), (lengths[i],))
        x = numba.carray(_as_pointer(x_addresses[i]), (lengths[i], n_dims))
        q = numba.carray(_as_pointer(q_addresses[i]), (lengths[i], 4))
        window = slice(out_offsets[i], out_offsets[i + 1])
        counts[i] = _pose_kernel(t, x, q, delta, tolerance, lam, out_t[window], out_x[window], out_q[window])


def _check_recording(t, x, q, label, normalize, scan):
    t, x_checked = check_samples(t, x, label, scan=scan)
    q = check_orientations(q, t.shape[0], label, normalize=normalize, scan=scan)
    return t, x_checked, q


def _run(t, x, q, delta, tolerance, lam, label, has_positions):
    """The kernel on one recording with room for ``n_samples + 1`` outputs, enough for any dense recording; a sparse
    one that overflows runs again with the proven bound (outputs lie on the path in order, at least
    ``delta - tolerance`` apart in ``d``, which the pose arc length bounds). A bad sample raises the message of
    :mod:`lfd.demos` naming ``label``. Returns the count and the output arrays."""
    def recheck():  # the kernel found a bad sample, or stopped before it checked them all: raise what is wrong
        _check_recording(t, x if has_positions else None, q, label, normalize=False, scan=True)

    def room(capacity):
        return np.empty(capacity), np.empty((capacity, x.shape[1])), np.empty((capacity, 4))

    out = room(t.shape[0] + 1)
    count = _pose_kernel(t, x, q, delta, tolerance, lam, *out)
    if count == _OVERFLOW:
        recheck()
        out = room(int(pose_arc_length(x, q, lam)[-1] / (delta - tolerance)) + 2)
        count = _pose_kernel(t, x, q, delta, tolerance, lam, *out)
    if count == _INVALID:
        recheck()
    if count < 0:  # pragma: no cover - the bound is a proof and the check raises; this guards both
        raise RuntimeError(f"demo '{label}': pose spatial sampling failed with code {count}; please report this")
    return count, out


def _finish(t, x, q, out, count, delta, tolerance, lam, include_end, label, has_positions) -> PoseSamples:
    position = x if has_positions else None
    if count < 2:
        length = pose_arc_length(position, q, lam)[-1]
        farthest = pose_distance(position, q, None if position is None else position[:1], q[:1], lam).max()
        what = "total angle" if position is None else "pose arc length"
        unit = " rad" if position is None else ""
        raise DemoError(
            f"demo '{label}': the path ({what} {length:.6g}{unit}, farthest point {farthest:.6g}{unit} from the start) "
            f"is shorter than delta = {delta:g}{unit}; spatial sampling would return the start point alone"
        )
    out_t, out_x, out_q = (array[:count].copy() for array in out)  # the n + 1 rows are not kept alive
    s = np.arange(count, dtype=np.float64) * delta
    if include_end:
        last = float(pose_distance(position[-1] if has_positions else None, q[-1], out_x[-1], out_q[-1], lam))
        if last > tolerance:
            end_q = q[-1] * (1.0 if q[-1] @ out_q[-1] >= 0.0 else -1.0)
            out_t, out_x = np.append(out_t, t[-1]), np.vstack([out_x, x[-1]])
            out_q, s = np.vstack([out_q, end_q]), np.append(s, s[-1] + last)
    return PoseSamples(t=out_t, x=out_x if has_positions else None, q=out_q, s=s, delta=delta, lam=lam)


def pose_spatial_sampling(
    t: np.ndarray,
    x: np.ndarray | None,
    q: np.ndarray,
    delta: float,
    lam: float | None = None,
    tolerance: float | None = None,
    include_end: bool = False,
    label: str = "demo",
    normalize: bool = False,
) -> PoseSamples:
    """Re-sample a pose recording at a constant step ``delta`` of the pose distance (Algorithm 1 on SE(3)/SO(3)).

    Parameters
    ----------
    t : array, shape (n_samples,)
        Sample times, non-decreasing (s).
    x : array, shape (n_samples, n_dims), or None
        Positions (m); None samples the orientation path alone, in radians.
    q : array, shape (n_samples, 4)
        Unit quaternions, scalar last ``(x, y, z, w)``; either sign.
    delta : float
        Step in ``d = sqrt(|dp|^2 + (lam * theta)^2)`` (m), or in ``theta`` (rad) without positions.
    lam : float
        Length scale (m/rad), ``>= 0``; needed with positions (0 samples by position alone and carries the
        orientation along), not used without.
    tolerance : float, optional
        Match tolerance in ``d``'s unit, ``0 <= tolerance < delta``; default ``delta * 1e-3``.
    include_end : bool
        Append the last sample after the trailing partial step (its ``s`` is the last ``s`` plus that step).
    label : str
        Names the demonstration in error messages.
    normalize : bool
        Divide each quaternion by its norm instead of refusing norms more than 1e-6 from 1.

    Returns
    -------
    PoseSamples
        ``.t`` (K,), ``.x`` (K, n_dims) or None, ``.q`` (K, 4), ``.s`` (K,) with ``s_k = k * delta``.

    Raises
    ------
    DemoError
        Bad input naming ``label``: shapes or lengths, NaN or infinite values, non-unit quaternions, decreasing times,
        or a path shorter than ``delta``.
    ValueError
        ``delta`` not positive and finite, ``tolerance`` outside ``[0, delta)``, ``lam`` missing, negative or infinite.
    """
    delta, tolerance = _check_step(delta, tolerance)
    lam = _check_lam(lam, x is not None, f"demo '{label}'")
    t, x_checked, q = _check_recording(t, x, q, label, normalize, scan=False)
    count, out = _run(t, x_checked, q, delta, tolerance, lam, label, x is not None)
    return _finish(t, x_checked, q, out, count, delta, tolerance, lam, include_end, label, x is not None)


def pose_spatial_sampling_batch(
    ts: Sequence[np.ndarray],
    xs: Sequence[np.ndarray] | None,
    qs: Sequence[np.ndarray],
    delta: float,
    lam: float | None = None,
    tolerance: float | None = None,
    include_end: bool = False,
    labels: Sequence[str] | None = None,
    normalize: bool = False,
) -> list[PoseSamples]:
    """Pose spatial sampling of many ragged recordings in one compiled call, in parallel over recordings.

    Parameters
    ----------
    ts : sequence of arrays, each shape (n_samples_i,)
    xs : sequence of arrays, each shape (n_samples_i, n_dims), or None
        All recordings share ``n_dims``; None for orientation-only sampling of every recording.
    qs : sequence of arrays, each shape (n_samples_i, 4)
        Unit quaternions ``(x, y, z, w)``.
    delta, lam, tolerance, include_end, normalize
        As in :func:`pose_spatial_sampling`.
    labels : sequence of str, optional
        Names of the recordings for error messages (default ``"0"``, ``"1"``, ...).

    Returns
    -------
    list of PoseSamples
        One per recording, equal to :func:`pose_spatial_sampling` on each.
    """
    delta, tolerance = _check_step(delta, tolerance)
    ts, qs = list(ts), list(qs)
    has_positions = xs is not None
    xs = list(xs) if has_positions else [None] * len(ts)
    labels = [str(i) for i in range(len(ts))] if labels is None else list(labels)
    lam = _check_lam(lam, has_positions, f"demos {', '.join(repr(label) for label in labels[:3])}{'...' if len(labels) > 3 else ''}")
    if not len(ts) == len(xs) == len(qs) == len(labels):
        raise ValueError(
            f"pose_spatial_sampling_batch: {len(ts)} time arrays, {len(xs)} position arrays, {len(qs)} orientation "
            f"arrays and {len(labels)} labels"
        )
    if not ts:
        return []
    checked = [
        _check_recording(t, x, q, label, normalize, scan=False)
        for t, x, q, label in zip(ts, xs, qs, labels, strict=True)
    ]
    n_dims = checked[0][1].shape[1]
    for (_, x, _), label in zip(checked, labels, strict=True):
        if x.shape[1] != n_dims:
            raise DemoError(f"demo '{label}': {x.shape[1]} dimensions, but demo '{labels[0]}' has {n_dims}")
    lengths = np.array([t.shape[0] for t, _, _ in checked], dtype=np.int64)
    placeholder = np.zeros(1)  # where an orientation-only recording's (n, 0) positions point
    t_addresses = np.array([_address(t) for t, _, _ in checked], dtype=np.intp)
    x_addresses = np.array([_address(x if x.size else placeholder) for _, x, _ in checked], dtype=np.intp)
    q_addresses = np.array([_address(q) for _, _, q in checked], dtype=np.intp)
    out_offsets = np.concatenate([[0], np.cumsum(np.minimum(lengths + 1, _FIRST_CAPACITY))]).astype(np.int64)
    out_t, out_x, out_q = np.empty(out_offsets[-1]), np.empty((out_offsets[-1], n_dims)), np.empty((out_offsets[-1], 4))
    counts = np.empty(len(checked), dtype=np.int64)
    _pose_batch_kernel(
        t_addresses, x_addresses, q_addresses, lengths, n_dims, out_offsets, delta, tolerance, lam, out_t, out_x,
        out_q, counts,
    )
    results = []
    for i, (t, x, q) in enumerate(checked):
        count = int(counts[i])
        window = slice(out_offsets[i], out_offsets[i] + max(count, 0))
        out = out_t[window], out_x[window], out_q[window]  # copied by _finish
        if count < 0:  # a bad sample (raises its message), or more outputs than samples (runs alone, growing)
            count, out = _run(t, x, q, delta, tolerance, lam, labels[i], has_positions)
        results.append(_finish(t, x, q, out, count, delta, tolerance, lam, include_end, labels[i], has_positions))
    return results
