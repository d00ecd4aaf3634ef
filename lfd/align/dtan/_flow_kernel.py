"""The CPAB flow of :class:`lfd.align.dtan.cpab._Flow` on the CPU, compiled: the forward routing and integration and
the backward pass's per-point and per-cell terms, one loop over the points instead of ~100 small tensor operations.

Every value is computed by the same float64 operations, in the same order, as the tensor code of
:mod:`lfd.align.dtan.cpab` (which CUDA runs): products and sums one rounding each (no fused multiply-add), the
cumulative sums and the scatter-adds in the points' order, the searches on the same prefix sums. The one sum whose
order the tensor code leaves to BLAS (the backward's weights of the cells crossed, an ``einsum``) stays a tensor
operation in :mod:`.cpab`. The transcendental functions (``exp``, ``expm1``, ``log1p``) are the C library's here
and torch's vectorized ones there, which agree to the last bit in all but rare cases; the flow's outputs are then
rounded to float32 (tested: the same warps and gradients as the tensor code).
"""

from __future__ import annotations

import math

import numba
import numpy as np

__all__ = ["flow_backward_cells", "flow_backward_points", "flow_forward"]

_SERIES_BELOW = 1e-3
_EPS = float(np.finfo(np.float64).eps)


@numba.njit(cache=True, nogil=True, inline="always")
def _log1p_ratio(u):  # pragma: no cover - compiled
    if u == 0.0:
        return 1.0
    safe = max(u, -1.0 + _EPS)
    return math.log1p(safe) / safe


@numba.njit(cache=True, nogil=True, inline="always")
def _travel_time(origin, target, v, a, valid):  # pragma: no cover - compiled
    safe_v = v if valid else 1.0
    gap = target - origin
    u = a * gap / safe_v if valid else 0.0
    return gap / safe_v * _log1p_ratio(u)


@numba.njit(cache=True, nogil=True, inline="always")
def _expm1_ratio(z):  # pragma: no cover - compiled
    if z == 0.0:
        return 1.0
    return math.expm1(z) / z


@numba.njit(cache=True, nogil=True, inline="always")
def _expm1_ratio_derivative(z):  # pragma: no cover - compiled
    if abs(z) < _SERIES_BELOW:
        return 0.5 + z * (1.0 / 3.0 + z * (0.125 + z / 30.0))
    return (math.exp(z) * (z - 1.0) + 1.0) / (z * z)


@numba.njit(cache=True, nogil=True, inline="always")
def _travel_derivatives(origin, gap, v, v_target, a):  # pragma: no cover - compiled
    ib = gap / (v * v_target)
    u = max(a * gap / v, -1.0 + 1e-12)
    if abs(u) < _SERIES_BELOW:
        ratio = 0.5 - u * (2.0 / 3.0 - u * (0.75 - 0.8 * u))
    else:
        ratio = (math.log1p(u) - u / (1.0 + u)) / (u * u)
    step = gap / v
    return origin * ib + step * step * ratio, ib


@numba.njit(cache=True, nogil=True, inline="always")
def _count_below(prefix, w, target, inclusive):  # pragma: no cover - compiled
    """How many of the non-decreasing ``prefix[w]`` are ``< target`` (``<= target`` when ``inclusive``), by
    bisection: ``torch.searchsorted(prefix[w], target, right=inclusive)``."""
    low, high = 0, prefix.shape[1]
    while low < high:
        middle = (low + high) // 2
        if prefix[w, middle] < target or (inclusive and prefix[w, middle] == target):
            low = middle + 1
        else:
            high = middle
    return low


@numba.njit(cache=True, nogil=True)
def _cells(affine, knots, time):  # pragma: no cover - compiled
    """Per warp and cell: the velocities at the cell's ends, whether it can be crossed within ``time`` rightward
    and leftward, and the prefix sums of the crossing times (a slow cell counts ``time + 1``)."""
    n_warps, n_cells = affine.shape[0], affine.shape[1]
    v_left = np.empty((n_warps, n_cells))
    v_right = np.empty((n_warps, n_cells))
    crossable_right = np.empty((n_warps, n_cells), dtype=np.bool_)
    crossable_left = np.empty((n_warps, n_cells), dtype=np.bool_)
    prefix_right = np.empty((n_warps, n_cells + 1))
    prefix_left = np.empty((n_warps, n_cells + 1))
    slow = time + 1.0
    for w in range(n_warps):
        prefix_right[w, 0] = 0.0
        prefix_left[w, 0] = 0.0
        for c in range(n_cells):
            slope, offset = affine[w, c, 0], affine[w, c, 1]
            low = slope * knots[c] + offset
            high = slope * knots[c + 1] + offset
            v_left[w, c], v_right[w, c] = low, high
            right = (low > 0.0) and (high > 0.0)
            left = (low < 0.0) and (high < 0.0)
            across_right = _travel_time(knots[c], knots[c + 1], low, slope, right)
            across_left = _travel_time(knots[c + 1], knots[c], high, slope, left)
            crossable_right[w, c] = right and across_right < time
            crossable_left[w, c] = left and across_left < time
            prefix_right[w, c + 1] = prefix_right[w, c] + (across_right if crossable_right[w, c] else slow)
            prefix_left[w, c + 1] = prefix_left[w, c] + (across_left if crossable_left[w, c] else slow)
    return v_left, v_right, crossable_right, crossable_left, prefix_right, prefix_left


@numba.njit(cache=True, nogil=True)
def flow_forward(affine, x, knots, time):  # pragma: no cover - compiled
    """``_Flow.forward``: ``affine`` (n_warps, n_cells, 2) and ``x`` (n_warps, n_points), float32 or float64, are
    computed on in float64 (the conversion is exact), ``knots`` (n_cells + 1,) as torch's float64 ``linspace`` gives
    them. Returns the end points in the dtype of ``x`` (rounded as torch's ``.to`` rounds), then the float64
    ``affine``, ``x`` and end points and what else the backward pass keeps."""
    affine, points_dtype_end = affine.astype(np.float64), np.empty(x.shape, dtype=x.dtype)
    x = x.astype(np.float64)
    n_warps, n_cells = affine.shape[0], affine.shape[1]
    n_points = x.shape[1]
    _, _, crossable_right, crossable_left, prefix_right, prefix_left = _cells(affine, knots, time)
    first = np.empty((n_warps, n_points), dtype=np.int64)
    final = np.empty((n_warps, n_points), dtype=np.int64)
    forward = np.empty((n_warps, n_points), dtype=np.bool_)
    free = np.empty((n_warps, n_points), dtype=np.bool_)
    inside = np.empty((n_warps, n_points), dtype=np.bool_)
    edge = np.empty((n_warps, n_points))
    v = np.empty((n_warps, n_points))
    v_edge = np.empty((n_warps, n_points))
    start = np.empty((n_warps, n_points))
    rest = np.empty((n_warps, n_points))
    end = np.empty((n_warps, n_points))
    for w in range(n_warps):
        for p in range(n_points):
            point = x[w, p]
            cell = min(max(math.floor(point * n_cells), 0.0), n_cells - 1.0)
            c = int(cell)
            a, b = affine[w, c, 0], affine[w, c, 1]
            velocity = a * point + b
            rightward = velocity > 0.0
            edge_index = c + 1 if rightward else c
            knot = knots[edge_index]
            velocity_edge = a * knot + b
            reaches = (velocity * velocity_edge > 0.0) and edge_index > 0 and edge_index < n_cells
            leave = _travel_time(point, knot, velocity, a, reaches)
            leaves = reaches and leave < time
            # knots passed: the sorted searches of the tensor code on the same prefix sums (which never decrease)
            below = _count_below(prefix_right, w, time - leave + prefix_right[w, c + 1], False)
            passed_right = min(below, n_cells) - c - 1
            below = _count_below(prefix_left, w, prefix_left[w, c] + leave - time, True)
            passed_left = c + 1 - max(below, 1)
            last = c
            if leaves:
                last = c + passed_right if rightward else c - passed_left
            if rightward:
                crossed = prefix_right[w, last] - prefix_right[w, c + 1]
            else:
                crossed = prefix_left[w, c] - prefix_left[w, last + 1]
            left_over = time - leave - crossed
            moved = last != c
            origin = knots[last + (0 if rightward else 1)] if moved else point
            remaining = max(left_over, 0.0) if moved else time
            a_last, b_last = affine[w, last, 0], affine[w, last, 1]
            value = origin + remaining * (a_last * origin + b_last) * _expm1_ratio(remaining * a_last)
            lower = -np.inf if last == 0 else knots[last]
            upper = np.inf if last == n_cells - 1 else knots[last + 1]
            inside[w, p] = value >= lower and value <= upper
            if value < lower:
                value = lower
            elif value > upper:
                value = upper
            first[w, p], final[w, p], forward[w, p] = c, last, rightward
            free[w, p] = moved and left_over >= 0.0
            edge[w, p], v[w, p], v_edge[w, p] = knot, velocity, velocity_edge
            start[w, p], rest[w, p], end[w, p] = origin, remaining, value
            points_dtype_end[w, p] = value
    return (points_dtype_end, affine, x, end, first, final, forward, free, inside, edge, v, v_edge, start, rest,
            crossable_right, crossable_left)


@numba.njit(cache=True, nogil=True)
def flow_backward_points(grad, affine, x, first, final, forward, free, inside, edge, v, v_edge, start, rest, end,
                         time):  # pragma: no cover - compiled
    """The per-point terms of ``_Flow.backward`` (``grad`` float32 or float64, computed on in float64): the gradient
    of the cell fields from the final cells and the start cells (two scatter-adds in the points' order), the weights
    of the cells crossed rightward and leftward and which cells each point crossed whole (``between``
    (n_warps, n_points, n_cells), 1.0 or 0.0, for the tensor code's batched product), and the gradient of the
    points in the dtype of ``grad``."""
    n_warps, n_cells = affine.shape[0], affine.shape[1]
    n_points = x.shape[1]
    grad_affine = np.zeros((n_warps, n_cells, 2))
    weight_right = np.empty((n_warps, n_points))
    weight_left = np.empty((n_warps, n_points))
    grad_points = np.empty((n_warps, n_points), dtype=grad.dtype)
    between = np.zeros((n_warps, n_points, n_cells))
    grad = grad.astype(np.float64)
    for w in range(n_warps):
        for p in range(n_points):
            g = grad[w, p] if inside[w, p] else 0.0
            k = final[w, p]
            a_final, b_final = affine[w, k, 0], affine[w, k, 1]
            r = rest[w, p]
            z = r * a_final
            d_slope = r * math.exp(z) * start[w, p] + b_final * r * r * _expm1_ratio_derivative(z)
            d_offset = r * _expm1_ratio(z)
            grad_affine[w, k, 0] += g * d_slope
            grad_affine[w, k, 1] += g * d_offset
        for p in range(n_points):
            g = grad[w, p] if inside[w, p] else 0.0
            k = final[w, p]
            a_final, b_final = affine[w, k, 0], affine[w, k, 1]
            weight = g * (a_final * end[w, p] + b_final) if free[w, p] else 0.0
            c = first[w, p]
            a = affine[w, c, 0]
            safe_v = v[w, p] if free[w, p] else 1.0
            safe_edge = v_edge[w, p] if free[w, p] else 1.0
            ia, ib = _travel_derivatives(x[w, p], edge[w, p] - x[w, p], safe_v, safe_edge, a)
            grad_affine[w, c, 0] += weight * ia
            grad_affine[w, c, 1] += weight * ib
            weight_right[w, p] = weight if forward[w, p] else 0.0
            weight_left[w, p] = 0.0 if forward[w, p] else weight
            grad_points[w, p] = g * math.exp(time * a) if k == c else weight / safe_v
            for cell in range(min(c, k) + 1, max(c, k)):
                between[w, p, cell] = 1.0
    return grad_affine, weight_right, weight_left, grad_points, between


@numba.njit(cache=True, nogil=True)
def flow_backward_cells(grad_affine, w_right, w_left, affine, knots, crossable_right, crossable_left, h,
                        like):  # pragma: no cover - compiled
    """Add the terms of the cells crossed whole (weights ``w_right``, ``w_left`` per warp and cell) to
    ``grad_affine`` in place; returns it in the dtype of the array ``like``."""
    n_warps, n_cells = affine.shape[0], affine.shape[1]
    for w in range(n_warps):
        for c in range(n_cells):
            slope, offset = affine[w, c, 0], affine[w, c, 1]
            low = slope * knots[c] + offset
            high = slope * knots[c + 1] + offset
            right, left = crossable_right[w, c], crossable_left[w, c]
            ia_r, ib_r = _travel_derivatives(knots[c], h, low if right else 1.0, high if right else 1.0, slope)
            ia_l, ib_l = _travel_derivatives(knots[c + 1], -h, high if left else 1.0, low if left else 1.0, slope)
            grad_affine[w, c, 0] += w_right[w, c] * ia_r + w_left[w, c] * ia_l
            grad_affine[w, c, 1] += w_right[w, c] * ib_r + w_left[w, c] * ib_l
    return grad_affine.astype(like.dtype)
