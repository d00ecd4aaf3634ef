"""Mathematics checked where it is not trivial: GMR's covariance with several components, the DTAN smoothness prior,
DTW-GI's Procrustes without reflections on mirrored data, and the demonstrated timing law at a low rate.

Oracles, each computed here: the law of total covariance over Gaussian components (scipy's normal density for the
responsibilities), the prior's covariance written entry by entry in the (a0, b0, a1, b1, ...) order of the cell
parameters, the best rotation in closed form (2-D: the angle ``atan2(sum y x x, sum y . x)``; 3-D: scipy's
``Rotation.align_vectors``, Kabsch) and a scan of angles, and a finite difference of ``s`` where the law is linear.
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy.stats import norm

from lfd.align import GMR
from lfd.align.dtwgi import procrustes
from lfd.align.gmr import regress
from lfd.demos import DemoSet

# ------------------------------------------------------------------------------------------------------- GMR


def _total_covariance(weights, means, covariances, phase):
    """Mean and covariance of x given the phase under a Gaussian mixture, component by component (no einsum)."""
    h = np.array([w * norm.pdf(phase, loc=mu[0], scale=np.sqrt(cov[0, 0]))
                  for w, mu, cov in zip(weights, means, covariances, strict=True)])
    h /= h.sum()
    conditional_means, conditional_covariances = [], []
    for mu, cov in zip(means, covariances, strict=True):
        gain = cov[1:, 0] / cov[0, 0]
        conditional_means.append(mu[1:] + gain * (phase - mu[0]))
        conditional_covariances.append(cov[1:, 1:] - np.outer(cov[1:, 0], cov[0, 1:]) / cov[0, 0])
    mean = sum(hk * mk for hk, mk in zip(h, conditional_means, strict=True))
    within = sum(hk * ck for hk, ck in zip(h, conditional_covariances, strict=True))
    between = sum(hk * np.outer(mk - mean, mk - mean) for hk, mk in zip(h, conditional_means, strict=True))
    return mean, within + between


def test_regress_covariance_is_the_law_of_total_covariance_over_three_components():
    rng = np.random.default_rng(5)
    weights = np.array([0.5, 0.3, 0.2])
    means = np.array([[0.2, 0.0, 1.0], [0.5, 2.0, -1.0], [0.8, -1.0, 0.5]])  # far apart: the between-term is large
    covariances = []
    for _ in range(3):
        a = rng.normal(size=(3, 3)) * 0.2
        covariances.append(a @ a.T + 0.02 * np.eye(3))
    covariances = np.array(covariances)
    phases = np.linspace(0.0, 1.0, 13)
    mean, covariance = regress(weights, means, covariances, phases)
    for i, phase in enumerate(phases):
        expected_mean, expected_covariance = _total_covariance(weights, means, covariances, phase)
        np.testing.assert_allclose(mean[i], expected_mean, rtol=1e-10, atol=1e-12)
        np.testing.assert_allclose(covariance[i], expected_covariance, rtol=1e-10, atol=1e-12)
    between = np.linalg.eigvalsh(covariance[6]).max()
    assert between > 0.1  # where components overlap, the spread of their means dominates: the case under test


def test_gmr_fit_reports_the_covariance_of_its_own_mixture():
    """Two strokes joined at a corner, several components with different means: the fitted mixture's own law."""
    rng = np.random.default_rng(1)
    t = np.linspace(0.0, 1.0, 80)
    corner = np.column_stack([np.minimum(t, 0.5) * 2.0, np.maximum(t - 0.5, 0.0) * 2.0])
    demos = DemoSet.from_arrays([corner + 0.02 * rng.normal(size=corner.shape) for _ in range(4)], [t] * 4, name="L")
    alignment = GMR(phase="time", n_components=4, n_points=21).fit(demos)
    learned = alignment.learned
    assert len(learned["weights"]) >= 2 and np.ptp(learned["means"][:, 1:], axis=0).max() > 0.5
    for i, phase in enumerate(learned["phase_grid"]):
        _, expected_covariance = _total_covariance(learned["weights"], learned["means"], learned["covariances"], phase)
        np.testing.assert_allclose(learned["covariance"][i], expected_covariance, rtol=1e-8, atol=1e-10)


# ------------------------------------------------------------------------------------------------------ DTAN


@pytest.mark.parametrize(("n_cells", "length_scale"), [(4, 0.1), (6, 0.3), (8, 0.05)])
def test_dtan_prior_is_its_written_formula_in_the_a_b_order(n_cells, length_scale):
    """Sigma_A[(c, p), (c', p')] = variance exp(-(x_c - x_c')^2 / (2 l^2)) [p == p'], A = (a0, b0, a1, b1, ...)."""
    import torch

    from lfd.align.dtan.cpab import CPA1D

    variance = 2.0
    cpa = CPA1D(n_cells, dtype=torch.float64)
    centres = (np.arange(n_cells) + 0.5) / n_cells
    sigma_a = np.zeros((2 * n_cells, 2 * n_cells))
    for c in range(n_cells):
        for d in range(n_cells):
            for p in range(2):  # 0: the slope a, 1: the offset b of the cell
                sigma_a[2 * c + p, 2 * d + p] = variance * np.exp(-((centres[c] - centres[d]) ** 2)
                                                                  / (2.0 * length_scale**2))
    basis = cpa.basis.numpy()
    expected = basis.T @ sigma_a @ basis
    covariance = np.linalg.inv(cpa.prior_precision(length_scale, variance).numpy())
    # the precision may carry a jitter of 1e-5 variance on the diagonal: within that, the written covariance
    np.testing.assert_allclose(covariance, expected, rtol=0, atol=2e-5 * variance)
    # the order matters: the other order (a0, a1, ..., b0, b1, ...) is far from it
    other = basis.T @ np.kron(np.eye(2), sigma_a[::2, ::2]) @ basis
    assert np.abs(other - expected).max() > 100 * 2e-5 * variance


# ---------------------------------------------------------------------------------------------------- DTW-GI


def _rotation_2d(angle: float) -> np.ndarray:
    return np.array([[np.cos(angle), -np.sin(angle)], [np.sin(angle), np.cos(angle)]])


def _mirrored(n_dims: int):
    rng = np.random.default_rng(2)
    y = rng.normal(size=(30, n_dims)) * np.arange(1, n_dims + 1)  # distinct spreads: a unique optimum
    mirror = np.eye(n_dims)
    mirror[0, 0] = -1.0
    x = y @ mirror.T + np.arange(n_dims) + 0.01 * rng.normal(size=(30, n_dims))
    return x, y


def test_procrustes_on_mirrored_2d_data_without_reflections_is_the_best_rotation():
    x, y = _mirrored(2)
    xc, yc = x - x.mean(0), y - y.mean(0)
    best = np.arctan2((yc[:, 0] * xc[:, 1] - yc[:, 1] * xc[:, 0]).sum(), (yc * xc).sum())  # closed form
    rotation, offset = procrustes(x, y, reflections=False)
    np.testing.assert_allclose(rotation, _rotation_2d(best), rtol=0, atol=1e-12)
    np.testing.assert_allclose(offset, x.mean(0) - _rotation_2d(best) @ y.mean(0), rtol=0, atol=1e-12)
    # and a scan of angles finds no rotation closer
    angles = np.linspace(-np.pi, np.pi, 3601)
    costs = [((xc - yc @ _rotation_2d(a).T) ** 2).sum() for a in angles]
    assert ((xc - yc @ rotation.T) ** 2).sum() <= min(costs) + 1e-12
    # with reflections on, the mirror itself is found
    mirror, _ = procrustes(x, y, reflections=True)
    np.testing.assert_allclose(mirror, np.diag([-1.0, 1.0]), atol=0.01)


def test_procrustes_on_mirrored_3d_data_without_reflections_is_kabsch():
    from scipy.spatial.transform import Rotation

    x, y = _mirrored(3)
    xc, yc = x - x.mean(0), y - y.mean(0)
    kabsch, _ = Rotation.align_vectors(xc, yc)  # the proper rotation R minimizing sum |x - R y|^2
    rotation, offset = procrustes(x, y, reflections=False)
    np.testing.assert_allclose(rotation, kabsch.as_matrix(), rtol=0, atol=1e-10)
    np.testing.assert_allclose(offset, x.mean(0) - kabsch.as_matrix() @ y.mean(0), rtol=0, atol=1e-10)
    assert np.linalg.det(rotation) == pytest.approx(1.0, abs=1e-12)


# ---------------------------------------------------------------------------------------------------- retime


@pytest.mark.parametrize(("duration", "fps"), [(1.1, 2.0), (0.7, 1.0), (2.05, 3.0)])
def test_demonstrated_law_at_a_low_rate_has_s_dot_the_derivative_of_s(duration, fps):
    """A demo at constant speed: s is linear in t on the output grid, so its finite difference is exact."""
    from lfd.retime import Demonstrated, retime

    t = np.linspace(0.0, duration, 12)
    s = 0.4 * t + 0.1
    length = 3.0
    stretch = np.ceil(duration * fps - 1e-9) / (fps * duration)
    assert abs(stretch - 1.0) > 0.1  # the demonstration's end falls far from a sample: time is stretched
    law = Demonstrated(t, s)
    grid, arc, speed = law.profile(length, fps)
    np.testing.assert_allclose(np.diff(arc) / np.diff(grid), speed[:-1], rtol=1e-9)
    np.testing.assert_allclose(speed, length / (duration * stretch), rtol=1e-9)
    assert arc[0] == 0.0 and arc[-1] == pytest.approx(length, rel=1e-12)
    # through retime on a straight path: the Cartesian speed is the same s_dot
    path = np.column_stack([np.linspace(0.0, length, 9), np.zeros(9)])
    trajectory = retime(path, law, fps)
    np.testing.assert_allclose(np.linalg.norm(trajectory.v, axis=1), trajectory.s_dot, rtol=1e-9)
    np.testing.assert_allclose(np.diff(trajectory.x[:, 0]) / np.diff(trajectory.t), trajectory.s_dot[:-1], rtol=1e-6)
