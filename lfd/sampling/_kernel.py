"""The compiled steps of spatial sampling that more than one module runs; private to :mod:`lfd.sampling`.

Position SS (:mod:`lfd.sampling.spatial`), pose SS (:mod:`lfd.sampling.pose`) and the streams of :mod:`lfd.online`
share these, each with its own loop over the samples:

* the step check (:func:`_check_step`, :func:`default_tolerance`, :func:`_check_lam`), the codes a kernel returns
  instead of a count (:data:`_INVALID`, :data:`_OVERFLOW`) and the single recording's first room
  (:data:`_FIRST_CAPACITY`);
* the sample tests and the position distance (:func:`_not_finite`, :func:`_distance_sq`) and the batch kernels'
  view of a caller's arrays where they lie (:func:`_address`, :func:`_as_pointer`);
* the INSERTION of position SS, the sphere's intersection with a segment (:func:`_insertion_fraction`);
* the quaternion angle (:func:`_angle`), which the pose metrics of :mod:`lfd.metrics` compute with too, and the
  pieces of pose SS built on it: the distance ``d``, the arcsine-free deletion test, the point ``P(u)`` of a
  segment, the root search of an insertion, the output's sign.

The module docstrings of :mod:`lfd.sampling.spatial` and :mod:`lfd.sampling.pose` give the method these steps make.
"""

from __future__ import annotations

import math

import numba
from numba import types
from numba.extending import intrinsic

from lfd.demos import UNIT_TOLERANCE

_INVALID = -2  # a kernel's count for a recording that fails validation (the message comes from check_samples)
_OVERFLOW = -1  # a kernel's count when its output arrays are full
_FIRST_CAPACITY = 1024  # outputs the single-recording form has room for before its first doubling
# the kernel's unit test on the squared norm, a hair looser than check_orientations' test on the norm, so that every
# quaternion the kernel refuses is refused with a message there too
_NORM_SQ_LOW = (1.0 - UNIT_TOLERANCE) ** 2 - 1e-12
_NORM_SQ_HIGH = (1.0 + UNIT_TOLERANCE) ** 2 + 1e-12


def default_tolerance(delta: float) -> float:
    """The tolerance used when none is given: ``delta * 1e-3``."""
    return delta * 1e-3


def _check_step(delta: float, tolerance: float | None) -> tuple[float, float]:
    try:
        delta = float(delta)
    except (TypeError, ValueError):
        raise ValueError(f"delta must be a positive number, got {delta!r}") from None
    tolerance = default_tolerance(delta) if tolerance is None else float(tolerance)
    if 0.0 <= tolerance < delta < math.inf:  # the common case in one test (NaN fails every comparison)
        return delta, tolerance
    if not math.isfinite(delta) or delta <= 0.0:
        raise ValueError(f"delta must be positive and finite, got {delta!r}")
    raise ValueError(f"tolerance must be in [0, delta) = [0, {delta:g}), got {tolerance!r}")


def _check_lam(lam, has_positions: bool, where: str) -> float:
    if not has_positions:
        return 1.0  # orientation-only: d is the angle itself
    if lam is None:
        raise ValueError(f"{where}: pose spatial sampling needs lam (m/rad), the length of one radian of rotation")
    try:
        lam = float(lam)
    except (TypeError, ValueError):
        raise ValueError(f"{where}: lam must be a non-negative number (m/rad), got {lam!r}") from None
    if not math.isfinite(lam) or lam < 0.0:
        raise ValueError(f"{where}: lam must be non-negative and finite (m/rad), got {lam!r}")
    return lam


@numba.njit(cache=True, nogil=True, inline="always")
def _not_finite(t, x, i):  # pragma: no cover - compiled
    """Whether ``t[i]`` or a value of ``x[i]`` is NaN or infinite (``v * 0`` is NaN exactly then).

    :func:`_start` asks it of the first and the last sample, the n-D form of each sample where it leaves its fast path
    (DELETION; the 3-D form makes the same test on the step it holds in registers). In the fast path a finite
    distance from the last output proves the position finite, and the times between a finite first and last time
    that never decrease (the kernels compare every ``t[j + 1] >= t[j]`` themselves, inline) are finite.
    """
    poison = t[i] * 0.0
    for m in range(x.shape[1]):
        poison += x[i, m] * 0.0
    return poison != 0.0


@numba.njit(cache=True, nogil=True)
def _distance_sq(x, i, current):  # pragma: no cover - compiled
    """``|x[i] - current|^2``, unrolled for the common three dimensions (NaN or inf when ``x[i]`` is not finite)."""
    if current.shape[0] == 3:
        a, b, c = x[i, 0] - current[0], x[i, 1] - current[1], x[i, 2] - current[2]
        return a * a + b * b + c * c
    total = 0.0
    for m in range(current.shape[0]):
        diff = x[i, m] - current[m]
        total += diff * diff
    return total


@numba.njit(cache=True, nogil=True, inline="always")
def _insertion_fraction(a_dot_seg, a_sq, seg_sq, inv_seg_sq, delta_sq):  # pragma: no cover - compiled
    """The fraction ``u`` in [0, 1] of the segment ``x[j] + u seg`` at distance delta ahead of ``c``:
    the larger root of ``seg_sq u^2 - 2 (a . seg) u + |a|^2 - delta^2 = 0`` with ``a = c - x[j]`` (the closest point
    when the sphere misses the line). ``inv_seg_sq = 1 / seg_sq``, computed with the segment: the division then
    leaves the chain from one output to the next (3-4 % on AutoLab at 1 mm)."""
    disc = a_dot_seg * a_dot_seg - seg_sq * (a_sq - delta_sq)
    u = (a_dot_seg + math.sqrt(disc)) * inv_seg_sq if disc > 0.0 else a_dot_seg * inv_seg_sq
    return min(max(u, 0.0), 1.0)


@intrinsic
def _as_pointer(typingctx, address):  # pragma: no cover - compiled
    """A float64 pointer from a memory address, so the batch kernel reads each caller's array where it lies."""
    signature = types.CPointer(types.float64)(types.intp)

    def codegen(context, builder, signature, arguments):
        return builder.inttoptr(arguments[0], context.get_value_type(types.CPointer(types.float64)))

    return signature, codegen


@numba.njit(cache=True)
def _address(array):  # pragma: no cover - compiled
    """Where ``array``'s data lies (``array.ctypes.data``, which costs 3 us from Python, 0.5 us here)."""
    return array.ctypes.data


@numba.njit(cache=True, nogil=True)
def _chord_sq(a, i, b, k):  # pragma: no cover - compiled
    """``|a - s b|^2``, ``s = sign <a, b>``, between unit quaternions ``a[i]`` and ``b[k]`` (rows of (n, 4) arrays,
    indexed in place: a row view would cost a reference count per sample): the squared chord on one hemisphere."""
    a0, a1, a2, a3 = a[i, 0], a[i, 1], a[i, 2], a[i, 3]
    b0, b1, b2, b3 = b[k, 0], b[k, 1], b[k, 2], b[k, 3]
    if a0 * b0 + a1 * b1 + a2 * b2 + a3 * b3 < 0.0:
        b0, b1, b2, b3 = -b0, -b1, -b2, -b3
    return (a0 - b0) ** 2 + (a1 - b1) ** 2 + (a2 - b2) ** 2 + (a3 - b3) ** 2


@numba.njit(cache=True, nogil=True)
def _angle(a, i, b, k):  # pragma: no cover - compiled
    """Rotation angle between unit quaternions ``a[i]`` and ``b[k]``: ``4 asin(|a - s b| / 2)`` (:func:`_chord_sq`)."""
    half_chord = 0.5 * math.sqrt(_chord_sq(a, i, b, k))
    if half_chord > 1.0:  # rounding; NaN stays NaN
        half_chord = 1.0
    return 4.0 * math.asin(half_chord)


@numba.njit(cache=True, nogil=True)
def _pose_distance_sq(cx, cq, x, q, i, lam):  # pragma: no cover - compiled
    """``d^2`` between the current pose ``cx`` (n_dims,), ``cq`` (1, 4) and row ``i`` of ``x`` (n, n_dims), ``q`` (n, 4)."""
    turn = lam * _angle(cq, 0, q, i)
    return _distance_sq(x, i, cx) + turn * turn


@numba.njit(cache=True, nogil=True, inline="always")
def _surely_deleted(cx, cq, x, q, i, weight_sq, bound_sq):  # pragma: no cover - compiled
    """Whether row ``i`` is closer to the current pose than ``delta - tolerance``, proven without the arcsine.

    With ``h`` the half chord of the quaternions, ``theta = 4 asin(h) <= 4 r h`` for ``h <= h_max``, where
    ``r = asin(h_max) / h_max`` (``asin(h) / h`` grows). The kernel puts ``h_max`` at the largest angle a deleted
    sample can have, ``asin(h_max) = (delta - tolerance) / (4 lam)`` (at most pi / 2, where asin ends); past it
    ``4 lam r h`` alone exceeds ``delta - tolerance``, so the test needs no cap on ``h``. ``r`` is 1 to a few parts
    in 1e6 at fine steps: only the samples that close to ``delta - tolerance``, one or two an output, go on to the
    exact test. ``weight_sq = (4 lam r)^2``; ``bound_sq`` is ``(delta - tolerance)^2`` less 1e-12 of it, far above the
    rounding of the exact test, so that what this proves the exact test finds too (the same outputs, bit for bit)."""
    return _distance_sq(x, i, cx) + weight_sq * (0.25 * _chord_sq(cq, 0, q, i)) < bound_sq


@numba.njit(cache=True, nogil=True)
def _point(x, q, j, end_q, omega, u, px, pq):  # pragma: no cover - compiled
    """``P(u)`` on segment ``j`` into ``px`` (1, n_dims) and ``pq`` (1, 4): positions lerp, the slerp from ``q[j]``
    to ``end_q[0, :4]``, which is ``q[j + 1]`` on the hemisphere of ``q[j]`` (the shorter arc), ``omega`` their
    angle, ``end_q[0, 4] = 1 / sin(omega)``."""
    for m in range(x.shape[1]):
        px[0, m] = x[j, m] + u * (x[j + 1, m] - x[j, m])
    if omega > 0.0:
        scale = end_q[0, 4]  # 1 / sin(omega), kept beside the quaternion: one sine less per point
        start_weight, end_weight = math.sin((1.0 - u) * omega) * scale, math.sin(u * omega) * scale
    else:
        start_weight, end_weight = 1.0, 0.0
    for m in range(4):
        pq[0, m] = start_weight * q[j, m] + end_weight * end_q[0, m]


@numba.njit(cache=True, nogil=True)
def _pose_insertion_fraction(x, q, j, end_q, omega, cx, cq, lam, delta, low, gap_at_end, px, pq):  # pragma: no cover
    """The ``u`` in ``[low, 1]`` with ``d(c, P(u)) = delta``: Illinois false position on a bracket of sign change.

    ``d(c, P(low)) < delta`` (``c`` itself, or a deleted sample) and ``gap_at_end = d(c, P(1)) - delta > 0``.
    """
    # as close as the rounding of d allows: a few ulps of the coordinates and of the angle's length, or of delta
    scale = lam * math.pi
    for m in range(cx.shape[0]):
        scale = max(scale, abs(cx[m]))
    enough = max(1e-13 * delta, 1e-15 * scale)
    _point(x, q, j, end_q, omega, low, px, pq)
    a, gap_a = low, math.sqrt(_pose_distance_sq(cx, cq, px, pq, 0, lam)) - delta
    b, gap_b = 1.0, gap_at_end
    if gap_a >= 0.0:  # pragma: no cover - the caller's cases exclude it; rounding could not reach it by more
        return low
    u = b
    side = 0
    for _ in range(200):
        u = (a * gap_b - b * gap_a) / (gap_b - gap_a)
        if not a < u < b:
            u = 0.5 * (a + b)
            if not a < u < b:  # the bracket is as narrow as floating point allows
                break
        _point(x, q, j, end_q, omega, u, px, pq)
        gap = math.sqrt(_pose_distance_sq(cx, cq, px, pq, 0, lam)) - delta
        if abs(gap) <= enough:
            break
        if gap < 0.0:
            a, gap_a = u, gap
            if side < 0:
                gap_b *= 0.5
            side = -1
        else:
            b, gap_b = u, gap
            if side > 0:
                gap_a *= 0.5
            side = 1
    return u


@numba.njit(cache=True, nogil=True)
def _emit(out_t, out_x, out_q, k, time, xs, qs, i, cx, cq):  # pragma: no cover - compiled
    """Write row ``i`` of ``xs`` / ``qs`` as output ``k`` (its quaternion on ``cq``'s hemisphere, normalized) at
    ``time`` and make it the current pose ``(cx, cq)``."""
    dot = qs[i, 0] * cq[0, 0] + qs[i, 1] * cq[0, 1] + qs[i, 2] * cq[0, 2] + qs[i, 3] * cq[0, 3]
    scale = (1.0 if dot >= 0.0 else -1.0) / math.sqrt(
        qs[i, 0] * qs[i, 0] + qs[i, 1] * qs[i, 1] + qs[i, 2] * qs[i, 2] + qs[i, 3] * qs[i, 3]
    )
    out_t[k] = time
    for m in range(xs.shape[1]):
        out_x[k, m] = xs[i, m]
        cx[m] = xs[i, m]
    for m in range(4):
        out_q[k, m] = scale * qs[i, m]
        cq[0, m] = scale * qs[i, m]
