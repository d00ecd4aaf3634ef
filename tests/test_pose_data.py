"""Pose data: synthetic co-manipulation with a closed-form orientation path, and LeRobot export/import of poses.

Oracles: the closed form ``R_z(yaw) R_x(tilt)`` built by scipy's ``Rotation.from_euler`` (independent of the
quaternion product the generator writes out), the Maxwell mean ``2 sigma sqrt(2 / pi)`` of the angle of an isotropic
Gaussian rotation vector, and lerobot's own reader for the written dataset.
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from lfd import sample_set
from lfd.align import Euclidean
from lfd.datasets import make_comanipulation, true_orientation
from lfd.lerobot import barycenter_demo, export_lerobot, load_lerobot
from lfd.retime import ConstantFeedRate, retime_set


def _angles(q1, q2):
    return (Rotation.from_quat(q1).inv() * Rotation.from_quat(q2)).magnitude()


def test_true_orientation_is_the_closed_form():
    s = np.linspace(0.0, 1.0, 101)
    yaw, tilt = 0.8 * (2.0 * s - 1.0), 0.5 * np.sin(2.0 * np.pi * s)
    expected = Rotation.from_euler("ZX", np.column_stack([yaw, tilt])).as_quat()  # intrinsic: R_z(yaw) R_x(tilt)
    assert _angles(true_orientation(s), expected).max() < 1e-12


def test_pose_demos_replay_the_orientation_under_the_positions_timing_law():
    sigma = 2e-3
    demos = make_comanipulation(n_demos=3, n_samples=400, orientation="sweep", rotation_noise=sigma, seed=4)
    plain = make_comanipulation(n_demos=3, n_samples=400, seed=4)
    errors = []
    for demo, flat, phase in zip(demos, plain, demos.meta["phase"], strict=True):
        assert demo.n_dims == 3 and demo.q.shape == (demo.n_samples, 4)
        np.testing.assert_array_equal(demo.x[:, :2], flat.x)  # same draws: the orientation comes on top
        assert np.abs(demo.x[:, 2]).max() < 10 * 1e-6  # z = 0 plus the sensor noise
        errors.append(_angles(true_orientation(phase), demo.q))  # the same true phase, pauses included
    errors = np.concatenate(errors)
    assert errors.mean() == pytest.approx(2.0 * sigma * np.sqrt(2.0 / np.pi), rel=0.05)
    assert demos.truth.shape == (1000, 3) and demos.truth_q.shape == (1000, 4)
    assert _angles(true_orientation(np.linspace(0.0, 1.0, 1000)), demos.truth_q).max() < 1e-12


@pytest.mark.parametrize(
    ("options", "message"),
    [({"orientation": "spin"}, "unknown orientation 'spin'"), ({"orientation": "sweep", "rotation_noise": -1.0},
                                                               "rotation_noise must be finite and >= 0")],
)
def test_bad_orientation_options_are_refused(options, message):
    with pytest.raises(ValueError, match=message):
        make_comanipulation(n_demos=1, n_samples=50, **options)


def test_lerobot_round_trip_of_poses(tmp_path):
    demos = make_comanipulation(n_demos=2, n_samples=300, orientation="sweep", seed=1)
    timed = retime_set(sample_set(demos, 0.01, lam=0.1), 50.0, ConstantFeedRate(0.1))
    barycenter = barycenter_demo(sample_set(demos, 0.01, lam=0.1), Euclidean(), 50.0)
    assert barycenter.q is not None
    root = export_lerobot(timed, tmp_path / "poses", barycenters={timed.name: barycenter})

    from lerobot.datasets.dataset_metadata import LeRobotDatasetMetadata

    meta = LeRobotDatasetMetadata("lfd/poses", root=root)
    assert meta.features["observation.state"]["names"] == ["x", "y", "z", "qx", "qy", "qz", "qw"]
    loaded = {group.name: group for group in load_lerobot(root)}
    for original, back in zip([*timed, barycenter], [*loaded[timed.name], loaded[f"{timed.name}/barycenter"][0]],
                              strict=True):
        np.testing.assert_allclose(back.x, original.x, atol=1e-6)  # float32 storage
        assert back.q.shape == original.q.shape
        assert _angles(back.q, original.q).max() < 1e-6
