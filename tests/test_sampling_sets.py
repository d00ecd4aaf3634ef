"""``sample_set`` on demos that carry orientations: position SS, the orientations carried along (issue 24).

Oracles: the plain-Python transcription of Algorithm 1 (tests/oracles/spatial_sampling.py) for the positions, and
scipy's ``Slerp`` (scipy.spatial.transform) at the output times for the orientations.
"""

from __future__ import annotations

import numpy as np
import pytest
from oracles import spatial_sampling as oracle
from scipy.spatial.transform import Rotation, Slerp

import lfd


def _pose_demos() -> lfd.DemoSet:
    """Three ragged pose recordings with pauses (repeated positions at new times) and turning orientations."""
    rng = np.random.default_rng(24)
    xs, qs, ts = [], [], []
    for n in (40, 55, 70):
        x = np.cumsum(rng.normal(0, 0.01, (n, 3)), axis=0)
        x[10:16] = x[10]  # a pause: the robot stands still while the clock runs
        xs.append(x)
        qs.append(Rotation.from_rotvec(np.cumsum(rng.normal(0, 0.05, (n, 3)), axis=0)).as_quat())
        ts.append(np.cumsum(rng.uniform(0.5, 1.5, n)) * 0.01)
    return lfd.DemoSet.from_arrays(xs, ts=ts, qs=qs, name="pose")


@pytest.mark.parametrize("include_end", [False, True])
def test_pose_demos_are_sampled_by_position_and_carry_their_orientations(include_end):
    demos = _pose_demos()
    delta = 0.01
    sampled = lfd.sample_set(demos, delta, include_end=include_end)
    positions_only = lfd.sample_set(lfd.DemoSet.from_arrays([d.x for d in demos], ts=[d.t for d in demos]), delta,
                                    include_end=include_end)
    assert sampled.has_orientation and len(sampled) == len(demos)
    assert sampled.meta == {"delta": delta, "lam": 0.0}
    for demo, out, plain in zip(demos, sampled, positions_only, strict=True):
        # positions, times and arc lengths: the position kernel's on the positions alone, bit for bit, and the
        # transcription of Algorithm 1's
        np.testing.assert_array_equal(out.x, plain.x)
        np.testing.assert_array_equal(out.t, plain.t)
        np.testing.assert_array_equal(out.s, plain.s)
        times, points = oracle.spatial_sampling(demo.t, demo.x, delta)
        assert out.n_samples == len(points) + (1 if include_end else 0)  # the end point after the partial step
        np.testing.assert_allclose(out.x[: len(points)], points, rtol=0, atol=1e-12)
        np.testing.assert_allclose(out.t[: len(times)], times, rtol=0, atol=1e-12)
        # orientations: the recording's slerp at every output time, unit, the same rotation up to the sign
        expected = Slerp(demo.t, Rotation.from_quat(demo.q))(out.t).as_quat()
        assert out.q.shape == (out.n_samples, 4)
        np.testing.assert_allclose(np.linalg.norm(out.q, axis=1), 1.0, rtol=0, atol=1e-12)
        np.testing.assert_allclose(np.abs(np.einsum("ij,ij->i", out.q, expected)), 1.0, rtol=0, atol=1e-12)
        # the first output is the first sample; with include_end the last is the last sample
        np.testing.assert_allclose(abs(out.q[0] @ demo.q[0]), 1.0, rtol=0, atol=1e-12)
        if include_end:
            np.testing.assert_array_equal(out.x[-1], demo.x[-1])
            np.testing.assert_allclose(abs(out.q[-1] @ demo.q[-1]), 1.0, rtol=0, atol=1e-12)
        # signs continuous from one output to the next
        assert np.all(np.einsum("ij,ij->i", out.q[1:], out.q[:-1]) >= 0.0)


def test_sample_demo_is_the_set_of_one_demo():
    demos = _pose_demos()
    for demo in demos:
        one = lfd.sample_demo(demo, 0.01)
        alone = lfd.sample_set(lfd.DemoSet((demo,), name=demo.label), 0.01)[0]
        for field in ("t", "x", "s", "q"):
            np.testing.assert_array_equal(getattr(one, field), getattr(alone, field))


def test_lam_still_chooses_pose_spatial_sampling():
    demos = _pose_demos()
    sampled = lfd.sample_set(demos, 0.01, lam=0.1)
    assert sampled.meta == {"delta": 0.01, "lam": 0.1}
    for demo, out in zip(demos, sampled, strict=True):
        single = lfd.pose_spatial_sampling(demo.t, demo.x, demo.q, 0.01, lam=0.1)
        np.testing.assert_array_equal(out.x, single.x)
        np.testing.assert_array_equal(out.q, single.q)
    # the turning adds pose arc length: pose SS gives more outputs than position SS on the same demos
    assert sum(sampled.lengths) > sum(lfd.sample_set(demos, 0.01).lengths)
