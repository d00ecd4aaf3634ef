"""Continuous piecewise-affine (CPA) velocity fields on [0, 1] and their closed-form integration (CPAB warps).

The unit interval is split into ``n_cells`` equal cells; in cell ``c`` the velocity is affine, ``v(x) = a_c x + b_c``.
The stacked parameters ``A = (a_0, b_0, ..., a_{nc-1}, b_{nc-1})`` must make ``v`` continuous at the interior knots
(and vanish at 0 and 1 with a zero boundary); those linear constraints ``L A = 0`` leave a null space, whose
orthonormal basis ``B`` (from the SVD of ``L``) gives ``A = B theta``. Integrating ``dx/dt = v(x)`` for unit time gives
a monotone diffeomorphism ``psi_theta`` of the line (of [0, 1] with a zero boundary). Within a cell the flow is closed
form,

    psi(x, t) = e^{t a} x + (b / a) (e^{t a} - 1) = x + t v(x) (e^{t a} - 1) / (t a),

and a point leaves its cell through the edge ``x_e`` it moves toward after ``t_hit = log(v(x_e) / v(x)) / a``; the
integration steps cell by cell until the time is spent. Every step is vectorized over a batch of warps and all grid
points, and every division and logarithm is written with ``expm1`` / ``log1p`` forms and safe denominators so that
neither the values nor the gradients turn NaN when ``a`` or ``v`` vanish.

References
----------
O. Freifeld, S. Hauberg, K. Batmanghelich, J. W. Fisher III, "Transformations Based on Continuous Piecewise-Affine
Velocity Fields", IEEE TPAMI 39(12), 2017.
"""

from __future__ import annotations

import numpy as np
import torch

__all__ = ["CPA1D", "resample", "velocity_basis"]

# Below these magnitudes the series of expm1(z)/z and log1p(u)/u replace the ratios (errors ~z^3, far below 1e-16).
_SERIES_BELOW = 1e-5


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

    def integrate(self, theta: torch.Tensor, points: torch.Tensor, time: float = 1.0) -> torch.Tensor:
        """Closed-form flow ``psi_theta(x, time)`` of each warp's points, all cells at once.

        Parameters
        ----------
        theta : tensor, shape (n_warps, theta_dim)
        points : tensor, shape (n_warps, n_points) or (n_points,)
            Start points; a 1-D tensor is shared by every warp.
        time : float
            Integration time (1 for the CPAB transformation).

        Returns
        -------
        tensor, shape (n_warps, n_points)
            Where each point is after ``time``; differentiable in ``theta`` and ``points``.

        Notes
        -----
        A point in cell ``c`` with ``v > 0`` reaches its right edge (knot ``c + 1``) after ``t_0``, and knot ``k``
        after ``t_0 + P_k - P_{c+1}``, where ``P`` is the prefix sum over cells of the time to cross each one;
        a cell that cannot be crossed within ``time`` (the velocity changes sign in it, or it is too slow) counts as
        longer than ``time``, so the knots beyond it are never reached. The final cell is then the start cell plus
        the number of knots reached before ``time`` (leftward flows likewise); the routing is done without
        gradients, and the differentiable flow follows the route: leave the start cell, cross the cells between,
        flow in the final cell for the time left.
        """
        n_warps = theta.shape[0]
        n_cells = self.n_cells
        if points.ndim == 1:
            points = points.expand(n_warps, -1)
        affine = self.affine(theta)
        slopes, offsets = affine[..., 0], affine[..., 1]
        knots = torch.linspace(0.0, 1.0, n_cells + 1, dtype=points.dtype, device=points.device)
        first = self.cell_of(points)
        a, b = torch.gather(affine, 1, first[..., None].expand(-1, -1, 2)).unbind(-1)
        v = a * points + b
        forward = v > 0
        edge_index = first + forward
        edge = knots[edge_index]
        v_left = slopes * knots[:-1] + offsets
        v_right = slopes * knots[1:] + offsets
        with torch.no_grad():
            # Time to cross each whole cell, rightward (left edge to right edge) and leftward, where it can be
            # crossed at all; a cell that cannot be crossed within time counts as slow (time + 1), so that
            # nothing passes it.
            slow = float(time) + 1.0
            across_right = _travel_time(knots[:-1], knots[1:], v_left, slopes, (v_left > 0) & (v_right > 0))
            across_left = _travel_time(knots[1:], knots[:-1], v_right, slopes, (v_left < 0) & (v_right < 0))
            crossable_right = (v_left > 0) & (v_right > 0) & (across_right < time)
            crossable_left = (v_left < 0) & (v_right < 0) & (across_left < time)
            v_edge = a * edge + b
            # It leaves through the edge it moves toward when the velocity keeps its sign up to it, and never
            # out of [0, 1] (with a zero boundary v_edge is 0 there; without, the end cells extend outward).
            reaches = (v * v_edge > 0) & (edge_index > 0) & (edge_index < n_cells)
            leave = _travel_time(points, edge, v, a, reaches)
            leaves = reaches & (leave < time)
            right = torch.where(crossable_right, across_right, slow)
            left = torch.where(crossable_left, across_left, slow)
            zero = right.new_zeros(n_warps, 1)
            prefix_right = torch.cat([zero, right.cumsum(1)], 1)  # (n_warps, n_cells + 1): time from knot 0 to knot k
            prefix_left = torch.cat([zero, left.cumsum(1)], 1)
            knot_index = torch.arange(n_cells + 1, device=points.device)
            # Rightward, knot k (c < k < n_cells) is reached at leave + P[k] - P[c + 1].
            entry = torch.gather(prefix_right, 1, first + 1)
            at = leave[..., None] + prefix_right[:, None, :] - entry[..., None]
            passed_right = ((knot_index > first[..., None]) & (knot_index < n_cells) & (at < time)).sum(-1)
            # Leftward, knot k (0 < k <= c) is reached at leave + Q[c] - Q[k].
            entry = torch.gather(prefix_left, 1, first)
            at = leave[..., None] + entry[..., None] - prefix_left[:, None, :]
            passed_left = ((knot_index <= first[..., None]) & (knot_index > 0) & (at < time)).sum(-1)
            final = first + torch.where(leaves, torch.where(forward, passed_right, -passed_left), 0)
            moved = final != first
        # With gradients now, and only where used: elsewhere v may vanish at an edge (and 1 / v^2 overflow).
        leave = _travel_time(points, edge, v, a, moved)
        across_right = _travel_time(knots[:-1], knots[1:], v_left, slopes, crossable_right)
        across_left = _travel_time(knots[1:], knots[:-1], v_right, slopes, crossable_left)
        # Time spent crossing the cells strictly between the first and the final one, from the prefix sums.
        zero = v_left.new_zeros(n_warps, 1)
        prefixes = torch.cat(
            [zero, torch.where(crossable_right, across_right, 0.0).cumsum(1), zero,
             torch.where(crossable_left, across_left, 0.0).cumsum(1)], 1
        )
        shift = torch.where(forward, 0, n_cells + 1)
        high = torch.where(forward, final, first) + shift
        low = torch.where(forward, first + 1, final + 1) + shift
        crossed = torch.gather(prefixes, 1, high) - torch.gather(prefixes, 1, low)
        # Then flow in the final cell from where the point entered it, for the time left.
        start = torch.where(moved, knots[final + ~forward], points)
        rest = torch.where(moved, torch.clamp(time - leave - crossed, min=0.0), torch.full_like(points, time))
        a, b = torch.gather(affine, 1, final[..., None].expand(-1, -1, 2)).unbind(-1)
        v = a * start + b
        end = start + rest * v * _expm1_ratio(rest * a)
        # Clamp bounds per cell; the end cells are open outward (their fields extend beyond [0, 1]).
        lower = torch.cat([knots.new_full((1,), -torch.inf), knots[1:-1]])
        upper = torch.cat([knots[1:-1], knots.new_full((1,), torch.inf)])
        return torch.clamp(end, lower[final], upper[final])

    def grid(self, n_points: int) -> torch.Tensor:
        """The uniform grid ``linspace(0, 1, n_points)`` on the basis' device and dtype, shape (n_points,)."""
        return torch.linspace(0.0, 1.0, n_points, dtype=self.basis.dtype, device=self.basis.device)


def resample(signals: torch.Tensor, positions: torch.Tensor) -> torch.Tensor:
    """Read a batch of multichannel signals at warped positions, by linear interpolation.

    Parameters
    ----------
    signals : tensor, shape (n_warps, n_channels, n_samples)
        Samples on the uniform grid ``linspace(0, 1, n_samples)``.
    positions : tensor, shape (n_warps, n_points)
        Where to read each signal, in [0, 1] (values outside are clamped to the ends).

    Returns
    -------
    tensor, shape (n_warps, n_channels, n_points)
        ``out[i, :, k] = signals[i](positions[i, k])``; differentiable in both inputs.
    """
    n_samples = signals.shape[-1]
    scaled = torch.clamp(positions, 0.0, 1.0) * (n_samples - 1)
    below = torch.clamp(torch.floor(scaled), 0, n_samples - 2).long()
    weight = (scaled - below).unsqueeze(1)
    index = below.unsqueeze(1).expand(-1, signals.shape[1], -1)
    low = torch.gather(signals, 2, index)
    high = torch.gather(signals, 2, index + 1)
    return low + weight * (high - low)


def _travel_time(
    origin: torch.Tensor, target: torch.Tensor, v: torch.Tensor, a: torch.Tensor, valid: torch.Tensor
) -> torch.Tensor:
    """Time to flow from ``origin`` to ``target`` in one cell, ``log(v_target / v) / a = (h / v) log1p(u) / u`` with
    ``h = target - origin`` and ``u = a h / v``; where ``valid`` is False (it never gets there) the value is finite
    and meaningless, with finite gradients."""
    safe_v = torch.where(valid, v, 1.0)
    gap = target - origin
    return gap / safe_v * _log1p_ratio(torch.where(valid, a * gap / safe_v, 0.0))


def _expm1_ratio(z: torch.Tensor) -> torch.Tensor:
    """``(e^z - 1) / z`` with its limit 1 at 0, finite with finite gradients everywhere."""
    small = z.abs() < _SERIES_BELOW
    safe = torch.where(small, 1.0, z)
    return torch.where(small, 1.0 + z / 2.0 + z * z / 6.0, torch.expm1(safe) / safe)


def _log1p_ratio(u: torch.Tensor) -> torch.Tensor:
    """``log(1 + u) / u`` for ``u > -1`` with its limit 1 at 0, finite with finite gradients everywhere."""
    small = u.abs() < _SERIES_BELOW
    safe = torch.where(small, 1.0, torch.clamp(u, min=-1.0 + torch.finfo(u.dtype).eps))
    return torch.where(small, 1.0 - u / 2.0 + u * u / 3.0, torch.log1p(safe) / safe)
