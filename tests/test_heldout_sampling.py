"""Spatial sampling's options and conventions that only hold if asked for: the end point in every path (single,
batch, set; positions and poses), the sign of the output quaternions, and bad times on samples the fast path deletes.

Oracles: closed forms. On a straight line (or a rotation about one fixed axis, or both at once) the outputs lie at
``k delta`` along the path, and the end point is the recording's last sample at arc length ``L``; the unit
quaternion of a rotation by ``theta`` about a unit axis ``a`` is ``(sin(theta / 2) a, cos(theta / 2))`` (scalar
last). The documented sign of the first output: its first non-zero component of ``(w, x, y, z)`` positive.
"""

from __future__ import annotations

import numpy as np
import pytest

import lfd
from lfd.demos import Demo, DemoError, DemoSet
from lfd.sampling import pose_spatial_sampling, pose_spatial_sampling_batch, spatial_sampling, spatial_sampling_batch

DELTA = 0.1


def _line(length: float, n_samples: int, n_dims: int = 3):
    """A straight line of ``length`` from the origin along (1, 2, 2, ...) / norm, with uneven times."""
    direction = np.arange(1, n_dims + 1, dtype=float)
    direction /= np.linalg.norm(direction)
    u = np.linspace(0.0, length, n_samples)
    return np.linspace(0.0, 2.0, n_samples) ** 1.5, u[:, None] * direction, direction


def _expected_line(length: float, direction: np.ndarray):
    """Arc lengths k delta up to the length, then the end: the closed form of SS with include_end."""
    steps = np.arange(int(np.floor(length / DELTA + 1e-9)) + 1) * DELTA
    s = np.append(steps, length)
    return s, s[:, None] * direction


@pytest.mark.parametrize("n_dims", [2, 3])
def test_include_end_appends_the_last_sample_in_the_single_the_batch_and_the_set_paths(n_dims):
    lengths = (1.05, 0.73, 2.0 + 0.5 * DELTA)
    recordings = [_line(length, 40 + 7 * i, n_dims) for i, length in enumerate(lengths)]
    single = [spatial_sampling(t, x, DELTA, include_end=True) for t, x, _ in recordings]
    batch = spatial_sampling_batch([t for t, _, _ in recordings], [x for _, x, _ in recordings], DELTA,
                                   include_end=True)
    demos = DemoSet(tuple(Demo(t=t, x=x, label=f"d{i}") for i, (t, x, _) in enumerate(recordings)), name="lines")
    sampled = lfd.sample_set(demos, DELTA, include_end=True)
    for i, ((t, x, direction), length) in enumerate(zip(recordings, lengths, strict=True)):
        s, points = _expected_line(length, direction)
        for out in (single[i], batch[i], sampled[i]):
            assert len(out.s) == len(s), f"recording {i}: {len(out.s)} points, the closed form has {len(s)}"
            np.testing.assert_allclose(out.s, s, rtol=0, atol=1e-12)
            np.testing.assert_allclose(out.x, points, rtol=0, atol=1e-12)
            assert out.t[-1] == t[-1] and np.array_equal(out.x[-1], x[-1])


def test_without_include_end_the_last_point_is_the_last_whole_step():
    t, x, direction = _line(1.05, 40)
    for out in (spatial_sampling(t, x, DELTA), spatial_sampling_batch([t], [x], DELTA)[0]):
        np.testing.assert_allclose(out.s, np.arange(11) * DELTA, rtol=0, atol=1e-12)
        np.testing.assert_allclose(out.x, (np.arange(11) * DELTA)[:, None] * direction, rtol=0, atol=1e-12)


# ------------------------------------------------------------------------------------------------------ poses


def _quaternion(axis, theta):
    """(sin(theta / 2) a, cos(theta / 2)) for each theta, shape (n, 4)."""
    axis = np.asarray(axis, dtype=float) / np.linalg.norm(axis)
    theta = np.asarray(theta, dtype=float)
    return np.column_stack([np.sin(theta / 2)[:, None] * axis, np.cos(theta / 2)])


def _hemisphere_steps(q: np.ndarray) -> np.ndarray:
    return np.einsum("ij,ij->i", q[1:], q[:-1])


@pytest.mark.parametrize("flip", ["alternating", "last", "none"])
def test_pose_end_point_keeps_the_hemisphere_of_the_outputs(flip):
    """A rotation of 1.05 rad about z, recorded with other signs: outputs at 0.1 k rad, then the end, all w > 0."""
    n, total = 60, 1.05
    theta = np.linspace(0.0, total, n)
    q = _quaternion([0, 0, 1], theta)
    signs = {"alternating": (-1.0) ** np.arange(n), "last": np.r_[np.ones(n - 1), -1.0], "none": np.ones(n)}[flip]
    recorded = q * signs[:, None]
    t = np.linspace(0.0, 3.0, n)
    expected_theta = np.append(np.arange(11) * DELTA, total)
    expected = _quaternion([0, 0, 1], expected_theta)
    outs = [pose_spatial_sampling(t, None, recorded, DELTA, include_end=True),
            pose_spatial_sampling_batch([t, t[:30]], None, [recorded, recorded[:30]], DELTA, include_end=True)[0]]
    for out in outs:
        np.testing.assert_allclose(out.s, expected_theta, rtol=0, atol=1e-9)
        np.testing.assert_allclose(out.q, expected, rtol=0, atol=1e-9)  # the sign too: continuous, w > 0
        assert (_hemisphere_steps(out.q) > 0).all() and out.t[-1] == t[-1]


def test_pose_end_point_with_positions_in_the_set_path():
    """Position and angle both linear in one fraction: the pose distance is too, L = sqrt(Lp^2 + (lam Theta)^2)."""
    n, lam, length_p, total = 50, 0.2, 0.3, 1.3
    u = np.linspace(0.0, 1.0, n)
    direction = np.array([0.6, 0.0, 0.8])
    x, q = u[:, None] * length_p * direction, _quaternion([1, 1, 0], u * total)
    q[-1] *= -1.0  # the recording's last quaternion on the other sign
    length = np.hypot(length_p, lam * total)
    demo = Demo(t=np.linspace(0.0, 2.0, n), x=x, q=q, label="pose")
    slower = demo.with_data(t=demo.t * 2.0, x=demo.x)
    out = lfd.sample_set(DemoSet((demo, slower), name="p"), DELTA, include_end=True, lam=lam)
    fractions = np.append(np.arange(int(length / DELTA) + 1) * DELTA, length) / length
    for sampled in out:
        np.testing.assert_allclose(sampled.s, fractions * length, rtol=0, atol=1e-9)
        np.testing.assert_allclose(sampled.x, fractions[:, None] * length_p * direction, rtol=0, atol=1e-9)
        np.testing.assert_allclose(sampled.q, _quaternion([1, 1, 0], fractions * total), rtol=0, atol=1e-9)
        assert (_hemisphere_steps(sampled.q) > 0).all()


@pytest.mark.parametrize("start", [(-0.6, 0.0, 0.0, 0.8), (0.6, 0.0, 0.0, -0.8), (0.0, -0.6, 0.0, 0.8),
                                   (0.0, 0.0, -1.0, 0.0), (0.0, -1.0, 0.0, 0.0)])
def test_first_output_has_its_first_nonzero_of_w_x_y_z_positive(start):
    """Starts with x < 0 < w (either sign as recorded), and with w = 0: the documented sign of output 0."""
    start = np.asarray(start)
    wxyz = start[[3, 0, 1, 2]]
    canonical = start * np.sign(wxyz[np.flatnonzero(wxyz)[0]])  # the oracle: the docstring's rule
    turn = _quaternion([0, 0, 1], np.linspace(0.0, 0.8, 30))  # then turn about z, applied after the start
    x1, y1, z1, w1 = turn.T
    x2, y2, z2, w2 = start
    path = np.column_stack([w1 * x2 + x1 * w2 + y1 * z2 - z1 * y2, w1 * y2 - x1 * z2 + y1 * w2 + z1 * x2,
                            w1 * z2 + x1 * y2 - y1 * x2 + z1 * w2, w1 * w2 - x1 * x2 - y1 * y2 - z1 * z2])
    t = np.linspace(0.0, 1.0, 30)
    for out in (pose_spatial_sampling(t, None, path, DELTA),
                pose_spatial_sampling_batch([t], None, [path], DELTA)[0],
                pose_spatial_sampling(t, np.zeros((30, 3)), path, DELTA, lam=1.0)):
        np.testing.assert_allclose(out.q[0], canonical, rtol=0, atol=1e-12)
        assert (_hemisphere_steps(out.q) > 0).all()


# ------------------------------------------------------------------------------------------- bad time, deleted


def _dense(n_dims: int):
    """500 samples 1 mm apart on a line: at delta = 0.1 m, all but about one in a hundred are deleted."""
    t, x, _ = _line(0.499, 500, n_dims)
    return np.linspace(0.0, 5.0, 500), x


@pytest.mark.parametrize("n_dims", [3, 2, 4])
@pytest.mark.parametrize("where", [50, 201, 498])
def test_a_decreasing_time_on_a_deleted_sample_is_refused_naming_it(n_dims, where):
    t, x = _dense(n_dims)
    assert np.linalg.norm(x[where] - x[where - 1]) < DELTA / 10  # the sample lies deep inside a deletion run
    t = t.copy()
    t[where] = t[where - 1] - 0.005  # back by half a period, then forward again
    pattern = rf"demo 'bad': times are not non-decreasing \(t\[{where}\]"
    with pytest.raises(DemoError, match=pattern):
        spatial_sampling(t, x, DELTA, label="bad")
    with pytest.raises(DemoError, match=pattern):
        spatial_sampling_batch([np.linspace(0, 1, 20), t], [np.linspace(0, 1, 20)[:, None] * np.ones(n_dims), x],
                               DELTA, labels=["good", "bad"])


@pytest.mark.parametrize("n_dims", [3, 2])
@pytest.mark.parametrize("what", ["t", "x"])
def test_a_nan_on_a_deleted_sample_is_refused_naming_it(n_dims, what):
    t, x = _dense(n_dims)
    t, x = t.copy(), x.copy()
    if what == "t":
        t[120] = np.nan
    else:
        x[120, 0] = np.nan
    with pytest.raises(DemoError, match=rf"demo 'bad': {what} has NaN values \(1 entries, first at sample 120\)"):
        spatial_sampling(t, x, DELTA, label="bad")
    with pytest.raises(DemoError, match=rf"demo 'bad': {what} has NaN values"):
        spatial_sampling_batch([t], [x], DELTA, labels=["bad"])


def test_the_pipeline_stages_pass_include_end_on():
    """SpatialResample and OptimalSpatialResample with include_end: every demo ends on its recording's last sample."""
    from lfd.pipeline import OptimalSpatialResample, SpatialResample
    from lfd.sampling import default_tolerance

    recordings = [_line(length, 60) for length in (1.05, 0.77)]
    demos = DemoSet(tuple(Demo(t=t, x=x, label=f"d{i}") for i, (t, x, _) in enumerate(recordings)), name="lines")
    fixed = SpatialResample(DELTA, include_end=True)(demos)
    for out, (t, x, direction), length in zip(fixed, recordings, (1.05, 0.77), strict=True):
        s, points = _expected_line(length, direction)
        np.testing.assert_allclose(out.s, s, rtol=0, atol=1e-12)
        np.testing.assert_allclose(out.x, points, rtol=0, atol=1e-12)
    optimal = OptimalSpatialResample(max_hausdorff=0.05, tolerance=0.01, delta_start=0.05, include_end=True)(demos)
    for out, (t, x, _), delta in zip(optimal, recordings, optimal.meta["resample"]["delta"], strict=True):
        assert np.linalg.norm(out.x[-1] - x[-1]) <= default_tolerance(delta)


@pytest.mark.parametrize("positions", [False, True])
def test_a_decreasing_time_on_a_deleted_pose_sample_is_refused_naming_it(positions):
    """The pose kernel: 400 samples of a 0.4 rad turn, 0.1 rad steps: sample 150 is deleted, its time goes back."""
    n = 400
    q = _quaternion([0, 1, 0], np.linspace(0.0, 0.4, n))
    x = np.linspace(0.0, 0.04, n)[:, None] * np.array([1.0, 0.0, 0.0]) if positions else None
    t = np.linspace(0.0, 4.0, n)
    t[150] = t[149] - 0.005
    pattern = r"demo 'bad': times are not non-decreasing \(t\[150\]"
    lam = 1.0 if positions else None
    with pytest.raises(DemoError, match=pattern):
        pose_spatial_sampling(t, x, q, DELTA, lam=lam, label="bad")
    with pytest.raises(DemoError, match=pattern):
        pose_spatial_sampling_batch([t], None if x is None else [x], [q], DELTA, lam=lam, labels=["bad"])
