"""Continuous piecewise-affine (CPA) velocity fields on [0, 1] and their closed-form integration (CPAB warps).

The unit interval is split into ``n_cells`` equal cells; in cell ``c`` the velocity is affine, ``v(x) = a_c x + b_c``.
The stacked parameters ``A = (a_0, b_0, ..., a_{nc-1}, b_{nc-1})`` must make ``v`` continuous at the interior knots
(and vanish at 0 and 1 with a zero boundary); those linear constraints ``L A = 0`` leave a null space, whose
orthonormal basis ``B`` (from the SVD of ``L``) gives ``A = B theta``. Integrating ``dx/dt = v(x)`` for unit time gives
a monotone diffeomorphism ``psi_theta`` of the line (of [0, 1] with a zero boundary). Within a cell the flow is closed
form,

    psi(x, t) = e^{t a} x + (b / a) (e^{t a} - 1) = x + t v(x) (e^{t a} - 1) / (t a),

and a point leaves its cell through the edge ``x_e`` it moves toward after ``t_hit = log(v(x_e) / v(x)) / a``.
Prefix sums of the times to cross whole cells give, for all points at once, the cell each one ends in (a sorted
search, no loop over cells); the flow is then closed form in that cell for the time left. The integration is an
autograd Function with analytic gradients, computed in float64, with ``expm1`` / ``log1p`` forms, series near 0 and
safe denominators so that neither values nor gradients turn NaN when ``a`` or ``v`` vanish.

References
----------
O. Freifeld, S. Hauberg, K. Batmanghelich, J. W. Fisher III, "Transformations Based on Continuous Piecewise-Affine
Velocity Fields", IEEE TPAMI 39(12), 2017.
"""

from __future__ import annotations

import functools

import numpy as np
import torch
from torch.autograd.function import once_differentiable

__all__ = ["CPA1D", "resample", "velocity_basis"]

# Below this magnitude the series of the derivatives' ratios replace their closed forms, which cancel badly near 0.
_SERIES_BELOW = 1e-3


def velocity_basis(n_cells: int, zero_boundary: bool = True) -> np.ndarray:
    """Orthonormal basis of the continuous piecewise-affine velocity fields on ``n_cells`` equal cells of [0, 1].

    Parameters
    ----------
    n_cells : int
        Number of cells, at least 2.
    zero_boundary : bool
        Also require ``v(0) = v(1) = 0``, so that every warp maps [0, 1] onto itself and keeps the end points.

    Returns
    -------
    basis : array, shape (2 * n_cells, theta_dim)
        Columns span the null space of the constraints; ``theta_dim = n_cells - 1`` with a zero boundary,
        ``n_cells + 1`` without.
    """
    if int(n_cells) != n_cells or n_cells < 2:
        raise ValueError(f"cpab: a tessellation needs at least 2 cells, got n_cells={n_cells!r}")
    n_cells = int(n_cells)
    rows = []
    for knot in range(1, n_cells):
        x = knot / n_cells
        row = np.zeros(2 * n_cells)
        row[2 * (knot - 1) : 2 * knot] = (x, 1.0)
        row[2 * knot : 2 * knot + 2] = (-x, -1.0)
        rows.append(row)
    if zero_boundary:
        first = np.zeros(2 * n_cells)
        first[1] = 1.0  # v(0) = b_0
        last = np.zeros(2 * n_cells)
        last[-2:] = (1.0, 1.0)  # v(1) = a_{nc-1} + b_{nc-1}
        rows += [first, last]
    constraints = np.array(rows)
    _, singular, vt = np.linalg.svd(constraints)
    rank = int((singular > 1e-10 * singular[0]).sum())
    return np.ascontiguousarray(vt[rank:].T)


class CPA1D(torch.nn.Module):
    """CPA velocity fields on [0, 1] and the warps they generate, for batches of parameter vectors.

    Parameters
    ----------
    n_cells : int
        Number of equal cells of [0, 1], at least 2.
    zero_boundary : bool
        Velocity zero at 0 and 1: warps are monotone bijections of [0, 1] that keep the end points. Without it the
        first and last cells' affine fields extend beyond the interval, and points may leave it.
    dtype : torch.dtype
        Dtype of the basis, and so of the computations (``.to(device)`` moves it like any module).

    Attributes
    ----------
    basis : tensor, shape (2 * n_cells, theta_dim)
        A buffer, orthonormal columns.
    theta_dim : int
    """

    def __init__(
        self,
        n_cells: int,
        zero_boundary: bool = True,
        dtype: torch.dtype = torch.float32,
    ) -> None:
        super().__init__()
        basis = velocity_basis(n_cells, zero_boundary)
        self.n_cells = int(n_cells)
        self.zero_boundary = zero_boundary
        self.register_buffer("basis", torch.as_tensor(basis, dtype=dtype))
        self.theta_dim = basis.shape[1]

    def prior_precision(self, length_scale: float, variance: float) -> torch.Tensor:
        """Precision of the Gaussian smoothness prior on ``theta``.

        The cell parameters ``A`` get a squared-exponential covariance over the cell centres,
        ``Sigma_A = variance * exp(-d^2 / (2 length_scale^2)) (x) I_2``; then ``theta = B^T A`` has covariance
        ``Sigma_theta = B^T Sigma_A B``, and the prior's negative log density is ``theta^T Sigma_theta^{-1} theta``
        (up to constants).

        Parameters
        ----------
        length_scale : float
            Correlation length of the velocity field, in units of the [0, 1] domain; larger is smoother.
        variance : float
            Prior variance; smaller keeps warps closer to the identity.

        Returns
        -------
        tensor, shape (theta_dim, theta_dim)
        """
        if not length_scale > 0 or not variance > 0:
            raise ValueError(f"cpab: the prior needs length_scale > 0 and variance > 0, got {length_scale}, {variance}")
        centres = (np.arange(self.n_cells) + 0.5) / self.n_cells
        distance = centres[:, None] - centres[None, :]
        cells = variance * np.exp(-(distance**2) / (2.0 * length_scale**2))
        basis = self.basis.detach().cpu().double().numpy()
        covariance = basis.T @ np.kron(cells, np.eye(2)) @ basis
        # A little jitter keeps the inverse finite when long length scales make the kernel nearly singular.
        covariance += 1e-5 * variance * np.eye(self.theta_dim)
        precision = np.linalg.inv(covariance)
        return torch.as_tensor((precision + precision.T) / 2.0, dtype=self.basis.dtype, device=self.basis.device)

    def affine(self, theta: torch.Tensor) -> torch.Tensor:
        """Per-cell slopes and offsets ``(a_c, b_c)``.

        Parameters
        ----------
        theta : tensor, shape (n_warps, theta_dim)

        Returns
        -------
        tensor, shape (n_warps, n_cells, 2)
        """
        return (theta @ self.basis.T).reshape(theta.shape[0], self.n_cells, 2)

    def cell_of(self, points: torch.Tensor) -> torch.Tensor:
        """Index of the cell holding each point (points outside [0, 1] go to the end cells), same shape, int64."""
        return torch.clamp(torch.floor(points * self.n_cells), 0, self.n_cells - 1).long()

    def velocity(self, theta: torch.Tensor, points: torch.Tensor) -> torch.Tensor:
        """Velocity ``v_theta(x)`` at ``points`` (n_warps, n_points) for ``theta`` (n_warps, theta_dim)."""
        affine = self.affine(theta)
        cells = self.cell_of(points)
        slope = torch.gather(affine[..., 0], 1, cells)
        offset = torch.gather(affine[..., 1], 1, cells)
        return slope * points + offset

    def integrate(
        self, theta: torch.Tensor, points: torch.Tensor, time: float = 1.0, compiled: bool | None = None
    ) -> torch.Tensor:
        """Closed-form flow ``psi_theta(x, time)`` of each warp's points, all cells at once.

        Parameters
        ----------
        theta : tensor, shape (n_warps, theta_dim)
        points : tensor, shape (n_warps, n_points) or (n_points,)
            Start points; a 1-D tensor is shared by every warp.
        time : float
            Integration time (1 for the CPAB transformation).
        compiled : bool, optional
            Run the flow's compiled CPU kernels (:mod:`lfd.align.dtan._flow_kernel`, the same operations in one loop
            over the points) instead of the tensor code; None: compiled on the CPU, tensors elsewhere (CUDA).

        Returns
        -------
        tensor, shape (n_warps, n_points)
            Where each point is after ``time``, in the dtype of ``points``; differentiable in ``theta`` and
            ``points`` (analytic gradients, :class:`_Flow`).

        Notes
        -----
        A point in cell ``c`` with ``v > 0`` reaches its right edge (knot ``c + 1``) after ``t_0``, and knot ``k``
        after ``t_0 + P_k - P_{c+1}``, where ``P`` is the prefix sum over cells of the time to cross each one;
        a cell that cannot be crossed within ``time`` (the velocity changes sign in it, or it is too slow) counts as
        longer than ``time``, so the knots beyond it are never reached. The final cell is the start cell plus the
        number of knots reached before ``time`` (leftward flows likewise); the point then flows in the final cell,
        from where it entered it, for the time left. The computation is done in float64.
        """
        if points.ndim == 1:
            points = points.expand(theta.shape[0], -1)
        if compiled is None:
            compiled = points.device.type == "cpu"
        return _Flow.apply(self.affine(theta), points, self.n_cells, float(time), bool(compiled))

    def grid(self, n_points: int) -> torch.Tensor:
        """The uniform grid ``linspace(0, 1, n_points)`` on the basis' device and dtype, shape (n_points,)."""
        return torch.linspace(0.0, 1.0, n_points, dtype=self.basis.dtype, device=self.basis.device)


class _Flow(torch.autograd.Function):
    """``psi(x, time)`` from the per-cell fields ``affine`` (n_warps, n_cells, 2) and the points (n_warps, n_points).

    The forward pass routes and integrates in closed form (:meth:`CPA1D.integrate`); the backward pass uses the
    analytic derivatives of the flow. A point that stays in its cell ``(a, b)`` ends at
    ``psi = e^{ta} x + b t E(ta)`` with ``E(z) = (e^z - 1) / z``, so ``dpsi/dx = e^{ta}``, ``dpsi/db = t E(ta)``,
    ``dpsi/da = t e^{ta} x + b t^2 E'(ta)``. A point that moves ends at the flow in its final cell from the entry knot
    for the time left, ``r = time - (travel times through the cells before)``; then ``dpsi/dr = v(psi)``, and a
    travel time ``T = int_p^q dy / v(y)`` through a cell has ``dT/db = -(q - p) / (v_p v_q)`` and
    ``dT/da = -int_p^q y / v^2 dy = -(p h / (v_p v_q) + h^2 / v_p^2 G(a h / v_p))``, with ``h = q - p`` and
    ``G(u) = (log1p(u) - u / (1 + u)) / u^2``; the start point's own travel time gives ``dpsi/dx = v(psi) / v(x)``.
    """

    @staticmethod
    def forward(
        ctx, affine: torch.Tensor, points: torch.Tensor, n_cells: int, time: float, compiled: bool = False
    ) -> torch.Tensor:
        ctx.compiled = compiled
        if compiled:
            from lfd.align.dtan._flow_kernel import flow_forward

            # the kernel takes the tensors as they are and computes in float64, as the tensor code below does
            knots = _knots(n_cells)
            ctx.n_cells, ctx.time = n_cells, time
            end, affine, x, *kept = flow_forward(
                affine.detach().contiguous().numpy(), points.detach().contiguous().numpy(), knots, time
            )
            ctx.kept = (affine, x, knots, *kept)
            return torch.from_numpy(end)
        dtype = points.dtype
        affine = affine.detach().double()
        x = points.detach().double()
        n_warps = affine.shape[0]
        slopes, offsets = affine[..., 0], affine[..., 1]
        knots = torch.linspace(0.0, 1.0, n_cells + 1, dtype=x.dtype, device=x.device)
        first = torch.clamp(torch.floor(x * n_cells), 0, n_cells - 1).long()
        a, b = torch.gather(affine, 1, first[..., None].expand(-1, -1, 2)).unbind(-1)
        v = a * x + b
        forward = v > 0
        edge_index = first + forward
        edge = knots[edge_index]
        v_edge = a * edge + b
        v_left = slopes * knots[:-1] + offsets
        v_right = slopes * knots[1:] + offsets
        # Time to cross each whole cell, rightward and leftward; a cell that cannot be crossed within time counts
        # as slow (time + 1), so that nothing passes it.
        across_right = _travel_time(knots[:-1], knots[1:], v_left, slopes, (v_left > 0) & (v_right > 0))
        across_left = _travel_time(knots[1:], knots[:-1], v_right, slopes, (v_left < 0) & (v_right < 0))
        crossable_right = (v_left > 0) & (v_right > 0) & (across_right < time)
        crossable_left = (v_left < 0) & (v_right < 0) & (across_left < time)
        # A point leaves through the edge it moves toward when the velocity keeps its sign up to it, and never out
        # of [0, 1] (with a zero boundary v_edge is 0 there; without, the end cells extend outward).
        reaches = (v * v_edge > 0) & (edge_index > 0) & (edge_index < n_cells)
        leave = _travel_time(x, edge, v, a, reaches)
        leaves = reaches & (leave < time)
        slow = time + 1.0
        zero = x.new_zeros(n_warps, 1)
        # (n_warps, n_cells + 1): time from knot 0 to each knot, rightward and leftward
        prefix_right = torch.cat([zero, torch.where(crossable_right, across_right, slow).cumsum(1)], 1)
        prefix_left = torch.cat([zero, torch.where(crossable_left, across_left, slow).cumsum(1)], 1)
        # Rightward, knot k (c < k < n_cells) is reached at leave + P[k] - P[c + 1], before time where
        # P[k] < time - leave + P[c + 1]; P grows with k, so a sorted search counts those knots. Leftward, knot k
        # (0 < k <= c) is reached at leave + Q[c] - Q[k], before time where Q[k] > Q[c] + leave - time.
        below = torch.searchsorted(prefix_right, time - leave + torch.gather(prefix_right, 1, first + 1))
        passed_right = torch.clamp(below, max=n_cells) - first - 1
        below = torch.searchsorted(prefix_left, torch.gather(prefix_left, 1, first) + leave - time, right=True)
        passed_left = first + 1 - torch.clamp(below, min=1)
        final = first + torch.where(leaves, torch.where(forward, passed_right, -passed_left), 0)
        moved = final != first
        # The time spent crossing the cells strictly between: no slow cell lies between, so the prefix sums serve.
        prefixes = torch.cat([prefix_right, prefix_left], 1)
        shift = torch.where(forward, 0, n_cells + 1)
        high = torch.where(forward, final, first) + shift
        low = torch.where(forward, first + 1, final + 1) + shift
        crossed = torch.gather(prefixes, 1, high) - torch.gather(prefixes, 1, low)
        left_over = time - leave - crossed
        start = torch.where(moved, knots[final + ~forward], x)
        rest = torch.where(moved, torch.clamp(left_over, min=0.0), time)
        a_final, b_final = torch.gather(affine, 1, final[..., None].expand(-1, -1, 2)).unbind(-1)
        end = start + rest * (a_final * start + b_final) * _expm1_ratio(rest * a_final)
        # Clamp bounds per cell; the end cells are open outward (their fields extend beyond [0, 1]).
        lower = torch.cat([knots.new_full((1,), -torch.inf), knots[1:-1]])[final]
        upper = torch.cat([knots[1:-1], knots.new_full((1,), torch.inf)])[final]
        inside = (end >= lower) & (end <= upper)
        end = torch.clamp(end, lower, upper)
        ctx.n_cells, ctx.time = n_cells, time
        ctx.save_for_backward(
            affine, x, first, final, forward, moved & (left_over >= 0), inside, edge, v, v_edge, start, rest, end,
            crossable_right, crossable_left,
        )
        return end.to(dtype)

    @staticmethod
    @once_differentiable
    def backward(ctx, grad: torch.Tensor):
        if ctx.compiled:
            return _Flow._compiled_backward(ctx, grad)
        (affine, x, first, final, forward, free, inside, edge, v, v_edge, start, rest, end, crossable_right,
         crossable_left) = ctx.saved_tensors
        n_cells, time = ctx.n_cells, ctx.time
        g = torch.where(inside, grad.double(), 0.0)
        slopes, offsets = affine[..., 0], affine[..., 1]
        knots = torch.linspace(0.0, 1.0, n_cells + 1, dtype=x.dtype, device=x.device)
        # In the final cell, at the fixed entry point and time left.
        a_final, b_final = torch.gather(affine, 1, final[..., None].expand(-1, -1, 2)).unbind(-1)
        z = rest * a_final
        d_slope = rest * torch.exp(z) * start + b_final * rest * rest * _expm1_ratio_derivative(z)
        d_offset = rest * _expm1_ratio(z)
        grad_affine = torch.zeros_like(affine)
        grad_affine.scatter_add_(1, final[..., None].expand(-1, -1, 2), torch.stack([g * d_slope, g * d_offset], -1))
        # Through the time left, for the points that moved: dpsi/dr = v(psi), dr = -dT of each cell passed.
        weight = torch.where(free, g * (a_final * end + b_final), 0.0)
        a, _ = torch.gather(affine, 1, first[..., None].expand(-1, -1, 2)).unbind(-1)
        safe_v = torch.where(free, v, 1.0)
        safe_edge = torch.where(free, v_edge, 1.0)
        ia, ib = _travel_derivatives(x, edge - x, safe_v, safe_edge, a)
        grad_affine.scatter_add_(1, first[..., None].expand(-1, -1, 2), torch.stack([weight * ia, weight * ib], -1))
        cell_index = torch.arange(n_cells, device=x.device)
        between = (
            (cell_index > torch.minimum(first, final)[..., None]) & (cell_index < torch.maximum(first, final)[..., None])
        ).double()
        w_right = torch.einsum("wn,wnc->wc", torch.where(forward, weight, 0.0), between)
        w_left = torch.einsum("wn,wnc->wc", torch.where(forward, 0.0, weight), between)
        v_left = slopes * knots[:-1] + offsets
        v_right = slopes * knots[1:] + offsets
        h = 1.0 / n_cells
        ia_r, ib_r = _travel_derivatives(
            knots[:-1], h, torch.where(crossable_right, v_left, 1.0), torch.where(crossable_right, v_right, 1.0), slopes
        )
        ia_l, ib_l = _travel_derivatives(
            knots[1:], -h, torch.where(crossable_left, v_right, 1.0), torch.where(crossable_left, v_left, 1.0), slopes
        )
        grad_affine += torch.stack([w_right * ia_r + w_left * ia_l, w_right * ib_r + w_left * ib_l], -1)
        grad_points = None
        if ctx.needs_input_grad[1]:
            unmoved = g * torch.exp(time * a)
            grad_points = torch.where(final == first, unmoved, weight / safe_v).to(grad.dtype)
        return grad_affine.to(grad.dtype), grad_points, None, None, None

    @staticmethod
    def _compiled_backward(ctx, grad: torch.Tensor):
        """The backward pass by :mod:`lfd.align.dtan._flow_kernel`; the weights of the cells crossed are summed by
        the batched matrix product that the tensor code's ``einsum`` calls, on tensors of the same shapes and
        strides."""
        from lfd.align.dtan._flow_kernel import flow_backward_cells, flow_backward_points

        (affine, x, knots, end, first, final, forward, free, inside, edge, v, v_edge, start, rest, crossable_right,
         crossable_left) = ctx.kept
        grad = grad.detach().contiguous().numpy()
        grad_affine, weight_right, weight_left, grad_points, between = flow_backward_points(
            grad, affine, x, first, final, forward, free, inside, edge, v, v_edge, start, rest, end, ctx.time
        )
        between = torch.from_numpy(between)
        # the batched product that the tensor code's einsum("wn,wnc->wc") runs, on operands of the same strides
        w_right = torch.bmm(torch.from_numpy(weight_right).unsqueeze(1), between)[:, 0]
        w_left = torch.bmm(torch.from_numpy(weight_left).unsqueeze(1), between)[:, 0]
        grad_affine = flow_backward_cells(grad_affine, w_right.numpy(), w_left.numpy(), affine, knots,
                                          crossable_right, crossable_left, 1.0 / ctx.n_cells, grad)
        points = torch.from_numpy(grad_points) if ctx.needs_input_grad[1] else None
        return torch.from_numpy(grad_affine), points, None, None, None


@functools.cache
def _knots(n_cells: int) -> np.ndarray:
    """The knots of ``n_cells`` cells, ``linspace(0, 1, n_cells + 1)`` as torch gives them in float64 (for the
    compiled kernels, which only read them)."""
    return torch.linspace(0.0, 1.0, n_cells + 1, dtype=torch.float64).numpy()


def _travel_derivatives(
    origin: torch.Tensor, gap: torch.Tensor | float, v: torch.Tensor, v_target: torch.Tensor, a: torch.Tensor
) -> tuple[torch.Tensor, torch.Tensor]:
    """``(int y / v^2 dy, int dy / v^2)`` from ``origin`` to ``origin + gap`` in one cell of slope ``a``, where
    ``v`` and ``v_target`` are the velocities at the two ends (nonzero, same sign)."""
    ib = gap / (v * v_target)
    u = torch.clamp(a * gap / v, min=-1.0 + 1e-12)
    small = u.abs() < _SERIES_BELOW
    safe = torch.where(small, 1.0, u)
    ratio = torch.where(
        small,
        0.5 - u * (2.0 / 3.0 - u * (0.75 - 0.8 * u)),
        (torch.log1p(safe) - safe / (1.0 + safe)) / (safe * safe),
    )
    return origin * ib + (gap / v) ** 2 * ratio, ib


def _expm1_ratio_derivative(z: torch.Tensor) -> torch.Tensor:
    """``d/dz (e^z - 1) / z = (e^z (z - 1) + 1) / z^2``, with its series near 0."""
    small = z.abs() < _SERIES_BELOW
    safe = torch.where(small, 1.0, z)
    return torch.where(
        small, 0.5 + z * (1.0 / 3.0 + z * (0.125 + z / 30.0)), (torch.exp(safe) * (safe - 1.0) + 1.0) / (safe * safe)
    )


def resample(signals: torch.Tensor, positions: torch.Tensor, compiled: bool | None = None) -> torch.Tensor:
    """Read a batch of multichannel signals at warped positions, by linear interpolation.

    Parameters
    ----------
    signals : tensor, shape (n_warps, n_channels, n_samples)
        Samples on the uniform grid ``linspace(0, 1, n_samples)``.
    positions : tensor, shape (n_warps, n_points)
        Where to read each signal, in [0, 1] (values outside are clamped to the ends).
    compiled : bool, optional
        Run the compiled CPU kernels (:mod:`lfd.align.dtan._resample_kernel`, the same operations) instead of the
        tensor code; None: compiled on the CPU where ``signals`` need no gradient and share the positions' dtype.

    Returns
    -------
    tensor, shape (n_warps, n_channels, n_points)
        ``out[i, :, k] = signals[i](positions[i, k])``; differentiable in both inputs (in the positions only, when
        compiled).
    """
    if compiled is None:
        compiled = (signals.device.type == "cpu" and positions.device.type == "cpu" and not signals.requires_grad
                    and signals.dtype == positions.dtype)
    if compiled:
        return _Resample.apply(signals, positions)
    n_samples = signals.shape[-1]
    scaled = torch.clamp(positions, 0.0, 1.0) * (n_samples - 1)
    below = torch.clamp(torch.floor(scaled), 0, n_samples - 2).long()
    weight = (scaled - below).unsqueeze(1)
    index = below.unsqueeze(1).expand(-1, signals.shape[1], -1)
    low = torch.gather(signals, 2, index)
    high = torch.gather(signals, 2, index + 1)
    return low + weight * (high - low)


class _Resample(torch.autograd.Function):
    """:func:`resample` by the compiled kernels, differentiable in the positions. The backward pass is torch's
    chain rule through the tensor code: ``grad * (high - low)`` per channel, summed over the channels by the tensor
    operation autograd uses (``sum_to``), then ``* (n_samples - 1)`` and zero where the positions were clamped."""

    @staticmethod
    def forward(ctx, signals: torch.Tensor, positions: torch.Tensor) -> torch.Tensor:
        from lfd.align.dtan._resample_kernel import resample_forward

        if signals.requires_grad:
            raise ValueError("cpab: the compiled resample gives no gradient to the signals; use compiled=False")
        positions = positions.detach().contiguous()
        out, ctx.slopes = resample_forward(signals.detach().contiguous().numpy(), positions.numpy())
        ctx.save_for_backward(positions)
        ctx.n_samples = signals.shape[-1]
        return torch.from_numpy(out)

    @staticmethod
    @once_differentiable
    def backward(ctx, grad: torch.Tensor):
        from lfd.align.dtan._resample_kernel import resample_backward_positions, resample_backward_products

        (positions,) = ctx.saved_tensors
        products = torch.from_numpy(resample_backward_products(grad.contiguous().numpy(), ctx.slopes))
        weight_grad = products.sum(1, keepdim=True) if products.shape[1] != 1 else products
        return None, torch.from_numpy(
            resample_backward_positions(weight_grad[:, 0].numpy(), positions.numpy(), ctx.n_samples)
        )


def _travel_time(
    origin: torch.Tensor, target: torch.Tensor, v: torch.Tensor, a: torch.Tensor, valid: torch.Tensor
) -> torch.Tensor:
    """Time to flow from ``origin`` to ``target`` in one cell, ``log(v_target / v) / a = (h / v) log1p(u) / u`` with
    ``h = target - origin`` and ``u = a h / v``; where ``valid`` is False (it never gets there) the value is finite
    and meaningless."""
    safe_v = torch.where(valid, v, 1.0)
    gap = target - origin
    return gap / safe_v * _log1p_ratio(torch.where(valid, a * gap / safe_v, 0.0))


def _expm1_ratio(z: torch.Tensor) -> torch.Tensor:
    """``(e^z - 1) / z`` with its limit 1 at 0 (``expm1`` keeps the ratio accurate for small ``z``)."""
    zero = z == 0
    safe = torch.where(zero, 1.0, z)
    return torch.where(zero, 1.0, torch.expm1(safe) / safe)


def _log1p_ratio(u: torch.Tensor) -> torch.Tensor:
    """``log(1 + u) / u`` for ``u > -1`` with its limit 1 at 0 (``log1p`` keeps it accurate for small ``u``)."""
    zero = u == 0
    safe = torch.where(zero, 1.0, torch.clamp(u, min=-1.0 + torch.finfo(u.dtype).eps))
    return torch.where(zero, 1.0, torch.log1p(safe) / safe)
