"""Pose spatial sampling on quaternions that lfd accepts as unit (norm within 1e-6 of 1, or float32 storage): they
are normalized before the kernel, so small steps neither crash nor bend. Oracle: scipy's rotation angle between
consecutive outputs, which must be delta (within the match tolerance)."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from lfd.sampling.pose import pose_spatial_sampling


def _steps(q: np.ndarray) -> np.ndarray:
    rotations = Rotation.from_quat(q)
    return (rotations[1:] * rotations[:-1].inv()).magnitude()


@pytest.mark.parametrize("delta", [1e-4, 3e-5, 1e-5])
@pytest.mark.parametrize("scale", [1 + 9e-7, 1 - 9e-7])
def test_accepted_near_unit_quaternions_at_small_steps(delta, scale):
    n = 200
    t = np.linspace(0.0, 1.0, n)
    q = Rotation.from_rotvec(np.outer(np.linspace(0.0, 0.01, n), [0.3, -0.4, 0.866])).as_quat() * scale
    sampled = pose_spatial_sampling(t, None, q, delta)
    np.testing.assert_allclose(_steps(sampled.q), delta, rtol=1.01e-3)  # the default tolerance is delta * 1e-3
    assert len(sampled.t) == int(0.01 * np.linalg.norm([0.3, -0.4, 0.866]) / delta + 1e-9) + 1


def test_float32_quaternions_are_sampled_as_their_normalized_values():
    """float32 storage leaves norms ~1e-7 off 1, inside the tolerance: the result is that of the unit quaternions."""
    n, delta, lam = 300, 2e-3, 0.1
    t = np.linspace(0.0, 2.0, n)
    x = np.column_stack([np.linspace(0, 0.05, n), np.zeros(n), np.zeros(n)])
    q32 = Rotation.from_rotvec(np.outer(np.linspace(0.0, 0.8, n), [0.0, 0.0, 1.0])).as_quat().astype(np.float32)
    unit = q32.astype(np.float64) / np.linalg.norm(q32.astype(np.float64), axis=1, keepdims=True)
    for position, step in ((x, delta), (None, 1e-4)):
        got = pose_spatial_sampling(t, position, q32, step, lam)
        want = pose_spatial_sampling(t, position, unit, step, lam)
        assert len(got.t) == len(want.t)  # (the unit input is normalized again: the last bit may differ)
        np.testing.assert_allclose(got.q, want.q, rtol=0, atol=1e-11)  # 1.6e-10 apart before (or a crash)
        np.testing.assert_allclose(got.t, want.t, rtol=0, atol=1e-10)
