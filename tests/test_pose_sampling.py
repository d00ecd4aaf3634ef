"""Pose spatial sampling (SO(3) and SE(3)): the invariants of position SS carried over, proven as properties.

Oracles: scipy.spatial.transform (Rotation for the geodesic angle, Slerp for the orientation on a segment), numpy for
the positions, and the position kernel of lfd (tested on its own in test_spatial_sampling.py) where the orientation
must not matter.
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation, Slerp

import lfd
from lfd import DemoError

PROPERTY = settings(max_examples=30, deadline=None, suppress_health_check=[HealthCheck.too_slow])


def angle(q1, q2):
    """Geodesic angle between rotations (rad), by scipy."""
    return (Rotation.from_quat(q1).inv() * Rotation.from_quat(q2)).magnitude()


def pose_d(x1, q1, x2, q2, lam):
    """The pose distance sqrt(|dp|^2 + (lam theta)^2) from numpy and scipy."""
    return np.sqrt(((np.asarray(x1) - np.asarray(x2)) ** 2).sum(axis=-1) + (lam * angle(q1, q2)) ** 2)


@st.composite
def pose_paths(draw, max_vertices: int = 16, positions: bool = True, under_a_quarter_turn: bool = False):
    """A pose polyline: times strictly increasing, positions (n, 3) or None, unit quaternions of random sign, a length
    scale, and a step that leaves the start ball; ``under_a_quarter_turn``: a step that weighs less than pi / 2 of
    rotation (``delta < lam pi / 2``), where ``d`` is convex along every segment that SS deletes or matches (see
    lfd.sampling.pose)."""
    rng = np.random.default_rng(draw(st.integers(0, 2**32 - 1)))
    n = draw(st.integers(2, max_vertices))
    x = np.cumsum(rng.normal(0.0, draw(st.sampled_from([0.01, 0.3])), (n, 3)), axis=0) if positions else None
    turn = draw(st.sampled_from([0.05, 0.5, 1.5]))  # rad per segment, scale of the rotation steps
    rotvecs = rng.normal(0.0, turn / np.sqrt(3), (n - 1, 3))
    rotations = [Rotation.from_rotvec(rng.normal(0.0, 2.0, 3))]
    for step in rotvecs:
        rotations.append(Rotation.from_rotvec(step) * rotations[-1])
    q = np.array([r.as_quat() for r in rotations]) * rng.choice([-1.0, 1.0], (n, 1))
    lam = draw(st.sampled_from([0.01, 0.1, 1.0])) if positions else 1.0
    reach = (pose_d(x, q, x[:1], q[:1], lam) if positions else angle(q, q[:1])).max()
    if reach < 1e-3:
        q[-1] = (Rotation.from_rotvec([0.0, 0.0, 1.0]) * Rotation.from_quat(q[-1])).as_quat()
        reach = (pose_d(x, q, x[:1], q[:1], lam) if positions else angle(q, q[:1])).max()
    delta = draw(st.floats(0.02, 0.9)) * reach * (1 + np.sqrt(2) * 1e-7)
    if under_a_quarter_turn:
        delta = min(delta, 0.99 * lam * np.pi / 2)
    t = np.concatenate([[0.0], np.cumsum(rng.uniform(0.1, 2.0, n - 1))])
    return t, x, q, lam, delta


def on_segments(out, t, x, q):
    """Each output's recording point at its own time: the segment holding it (times increase strictly), its position
    by linear interpolation and its orientation by scipy's Slerp between the segment's ends."""
    j = np.clip(np.searchsorted(t, out.t, side="right") - 1, 0, len(t) - 2)
    expected_q = np.array(
        [Slerp(t[i : i + 2], Rotation.from_quat(q[i : i + 2]))(time).as_quat() for i, time in zip(j, out.t, strict=True)]
    )
    if x is None:
        return None, expected_q
    u = ((out.t - t[j]) / (t[j + 1] - t[j]))[:, None]
    return x[j] + u * (x[j + 1] - x[j]), expected_q


def replay(t, x, q, rng, extra_samples: bool = True):
    """The same pose path under another timing law: pauses on the vertices, new times and random quaternion signs,
    and with ``extra_samples`` samples added on the segments (positions lerp, orientations scipy's Slerp, one shared
    fraction)."""
    times, points, quats = [t[0]], [x[0]], [q[0]]
    for i in range(len(t) - 1):
        for u in np.sort(rng.uniform(0, 1, rng.integers(0, 4) if extra_samples else 0)):
            times.append(t[i] + u * (t[i + 1] - t[i]))
            points.append(x[i] + u * (x[i + 1] - x[i]))
            quats.append(Slerp(t[i : i + 2], Rotation.from_quat(q[i : i + 2]))(times[-1]).as_quat())
        for _ in range(1 + int(rng.integers(0, 3))):  # the vertex, then a pause on it
            times.append(t[i + 1])
            points.append(x[i + 1])
            quats.append(q[i + 1])
    quats = np.array(quats) * rng.choice([-1.0, 1.0], (len(quats), 1))
    dt = rng.exponential(1.0, len(times) - 1) * rng.choice([0.0, 0.1, 1.0, 10.0], len(times) - 1)
    return np.concatenate([[0.0], np.cumsum(dt)]), np.array(points), quats


@PROPERTY
@given(pose_paths())
def test_points_are_delta_apart_in_the_pose_distance(case):
    t, x, q, lam, delta = case
    out = lfd.pose_spatial_sampling(t, x, q, delta, lam)
    steps = pose_d(out.x[1:], out.q[1:], out.x[:-1], out.q[:-1], lam)
    assert np.all(np.abs(steps - delta) <= delta * 1e-3 * (1 + 1e-9) + 1e-12)
    np.testing.assert_allclose(out.s, np.arange(len(out)) * delta)
    assert np.all(np.diff(out.t) >= 0) and out.t[0] == t[0]
    np.testing.assert_allclose(np.linalg.norm(out.q, axis=1), 1.0, atol=1e-12)


@PROPERTY
@given(pose_paths())
def test_points_lie_on_the_lerp_and_slerp_of_their_segment(case):
    t, x, q, lam, delta = case
    out = lfd.pose_spatial_sampling(t, x, q, delta, lam)
    expected_x, expected_q = on_segments(out, t, x, q)
    np.testing.assert_allclose(out.x, expected_x, atol=1e-9 * (1 + np.abs(x).max()))
    assert angle(out.q, expected_q).max() < 1e-8


@PROPERTY
@given(pose_paths())
def test_sampling_reaches_the_end(case):
    """After the last output every remaining sample was deleted: the end lies within delta + tolerance of it."""
    t, x, q, lam, delta = case
    out = lfd.pose_spatial_sampling(t, x, q, delta, lam)
    assert pose_d(x[-1], q[-1], out.x[-1], out.q[-1], lam) < delta * (1 + 1e-3) + 1e-12


@pytest.mark.parametrize("lam", [0.0, 0.05, 2.0])
@pytest.mark.parametrize("length_over_delta", [1.3, 7.6, 40.45])
def test_one_geodesic_segment_gives_the_closed_form(lam, length_over_delta):
    """A single segment is a geodesic: outputs at s = k delta, k = 0..floor(L / delta), the arc left after the last
    below delta; positions lerp, orientations a constant-axis rotation of angle k delta-fraction."""
    x = np.array([[0.1, -0.2, 0.3], [0.4, 0.2, -0.1]])
    start = Rotation.from_rotvec([0.3, -0.2, 1.0])
    turn = np.array([0.0, 2.0, 1.0]) / np.sqrt(5) * 2.5  # 2.5 rad about a fixed axis
    q = np.array([start.as_quat(), (Rotation.from_rotvec(turn) * start).as_quat()])
    length = np.sqrt(((x[1] - x[0]) ** 2).sum() + (lam * 2.5) ** 2)
    delta = length / length_over_delta
    out = lfd.pose_spatial_sampling([0.0, 2.0], x, q, delta, lam)
    count = int(np.floor(length_over_delta)) + 1
    assert len(out) == count
    u = np.arange(count) * delta / length
    np.testing.assert_allclose(out.t, 2.0 * u, atol=1e-12)
    np.testing.assert_allclose(out.x, x[0] + u[:, None] * (x[1] - x[0]), atol=1e-12)
    expected = Rotation.from_rotvec(u[:, None] * turn) * start
    assert angle(out.q, expected.as_quat()).max() < 1e-9
    assert length - out.s[-1] < delta


@PROPERTY
@given(pose_paths(), st.integers(0, 2**32 - 1))
def test_output_ignores_pauses_and_the_timing_law(case, seed):
    """The same samples with pauses, new times and flipped signs: the same output, for any step."""
    t, x, q, lam, delta = case
    replay_t, replay_x, replay_q = replay(t, x, q, np.random.default_rng(seed), extra_samples=False)
    base = lfd.pose_spatial_sampling(t, x, q, delta, lam, tolerance=0.0)
    other = lfd.pose_spatial_sampling(replay_t, replay_x, replay_q, delta, lam, tolerance=0.0)
    assert len(other) == len(base)
    np.testing.assert_allclose(other.x, base.x, atol=1e-9 * (1 + np.abs(x).max()))
    assert angle(other.q, base.q).max() < 1e-8


@PROPERTY
@given(pose_paths(under_a_quarter_turn=True), st.integers(0, 2**32 - 1))
def test_output_ignores_samples_added_on_the_segments(case, seed):
    """The same path with extra samples on its segments as well: the same output while a step weighs less than a
    quarter turn (beyond it a segment can pass farther than delta from the last output between two samples within
    delta, which SS, deciding on samples, does not see: lfd.sampling.pose)."""
    t, x, q, lam, delta = case
    replay_t, replay_x, replay_q = replay(t, x, q, np.random.default_rng(seed))
    base = lfd.pose_spatial_sampling(t, x, q, delta, lam, tolerance=0.0)
    other = lfd.pose_spatial_sampling(replay_t, replay_x, replay_q, delta, lam, tolerance=0.0)
    assert len(other) == len(base)
    np.testing.assert_allclose(other.x, base.x, atol=1e-9 * (1 + np.abs(x).max()))
    assert angle(other.q, base.q).max() < 1e-8


def test_a_sample_within_the_tolerance_of_delta_is_emitted_as_recorded():
    """MATCH: poses on one geodesic, each 0.9998 delta from the one before (inside the default tolerance of 1e-3
    delta): every sample is an output, its position and time bit for bit."""
    k = np.arange(6.0)
    x = k[:, None] * [0.003, 0.004, 0.0]  # 5 mm a step
    q = Rotation.from_rotvec(k[:, None] * [0.0, 0.0, 0.05]).as_quat()  # 0.05 rad a step, 5 mm at lam = 0.1 m/rad
    t = np.cumsum([0.0, 0.7, 0.1, 2.0, 0.3, 0.9])
    step = np.hypot(0.005, 0.1 * 0.05)
    out = lfd.pose_spatial_sampling(t, x, q, step / 0.9998, lam=0.1)
    np.testing.assert_array_equal(out.x, x)
    np.testing.assert_array_equal(out.t, t)
    assert angle(out.q, q).max() < 1e-12


def test_beyond_a_quarter_turn_a_sample_added_on_a_segment_can_change_the_output():
    """The other side of the limit above, in closed form: orientation only, turns about z of 0, 170, 190 and 178
    degrees, delta = 175 degrees. The segment 170 -> 190 passes through the half turn (180 degrees from the start)
    between two samples 170 degrees from it. SS deletes both and emits at 185 degrees, on the last segment; with a
    sample added at 180 degrees it emits at 175 degrees, the first point of the path at delta."""
    def turns(degrees):
        return Rotation.from_rotvec(np.radians(degrees)[:, None] * [0.0, 0.0, 1.0]).as_quat()

    delta = np.radians(175.0)
    base = lfd.pose_spatial_sampling([0.0, 1.0, 2.0, 3.0], None, turns([0, 170, 190, 178]), delta, tolerance=0.0)
    denser = lfd.pose_spatial_sampling([0.0, 1.0, 1.5, 2.0, 3.0], None, turns([0, 170, 180, 190, 178]), delta, tolerance=0.0)
    assert len(base) == len(denser) == 2
    assert angle(base.q[1], turns([185])[0]) < 1e-9
    assert angle(denser.q[1], turns([175])[0]) < 1e-9


@PROPERTY
@given(pose_paths(), st.integers(0, 2**32 - 1))
def test_flipping_quaternion_signs_changes_nothing(case, seed):
    t, x, q, lam, delta = case
    flips = np.random.default_rng(seed).choice([-1.0, 1.0], (len(q), 1))
    base = lfd.pose_spatial_sampling(t, x, q, delta, lam)
    flipped = lfd.pose_spatial_sampling(t, x, q * flips, delta, lam)
    for name in ("t", "x", "q", "s"):
        np.testing.assert_array_equal(getattr(flipped, name), getattr(base, name))
    # the output is sign-continuous: each quaternion on the hemisphere of the one before
    assert np.all((base.q[1:] * base.q[:-1]).sum(axis=1) >= 0)


@PROPERTY
@given(pose_paths(), st.sampled_from([0.0, 1e-3, 1.0]))
def test_constant_orientation_equals_position_sampling(case, lam):
    t, x, q, _, _ = case
    reach = np.linalg.norm(x - x[0], axis=1).max()
    delta = 0.3 * reach * (1 + np.sqrt(2) * 1e-7)
    constant = np.repeat(q[:1], len(q), axis=0)
    pose = lfd.pose_spatial_sampling(t, x, constant, delta, lam)
    position = lfd.spatial_sampling(t, x, delta)
    assert len(pose) == len(position)
    np.testing.assert_allclose(pose.x, position.x, atol=1e-9 * (1 + np.abs(x).max()))
    np.testing.assert_allclose(pose.t, position.t, atol=1e-9 * (1 + t[-1]))
    assert angle(pose.q, np.repeat(q[:1], len(pose), axis=0)).max() < 1e-12


@PROPERTY
@given(pose_paths())
def test_lam_zero_ignores_orientation_and_carries_it_along(case):
    t, x, q, _, _ = case
    reach = np.linalg.norm(x - x[0], axis=1).max()
    delta = 0.3 * reach * (1 + np.sqrt(2) * 1e-7)
    position = lfd.spatial_sampling(t, x, delta)
    for lam in (0.0, 1e-12):
        pose = lfd.pose_spatial_sampling(t, x, q, delta, lam)
        assert len(pose) == len(position)
        np.testing.assert_allclose(pose.x, position.x, atol=1e-8 * (1 + np.abs(x).max()))
        _, expected_q = on_segments(pose, t, x, q)
        assert angle(pose.q, expected_q).max() < 1e-8


@PROPERTY
@given(pose_paths(positions=False))
def test_without_positions_samples_the_orientation_in_radians(case):
    t, _, q, _, delta = case
    out = lfd.pose_spatial_sampling(t, None, q, delta)
    assert out.x is None
    assert np.all(np.abs(angle(out.q[1:], out.q[:-1]) - delta) <= delta * 1e-3 * (1 + 1e-9) + 1e-12)
    _, expected_q = on_segments(out, t, None, q)
    assert angle(out.q, expected_q).max() < 1e-8
    # the same as pose sampling with the positions standing still and one metre per radian
    still = lfd.pose_spatial_sampling(t, np.zeros((len(t), 3)), q, delta, lam=1.0)
    np.testing.assert_array_equal(still.q, out.q)
    np.testing.assert_array_equal(still.t, out.t)


@settings(max_examples=20, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.lists(pose_paths(max_vertices=10), min_size=1, max_size=5), st.booleans())
def test_batch_equals_one_by_one(cases, with_positions):
    lam = cases[0][3]
    delta = min(case[4] for case in cases) if with_positions else 0.05
    singles, ts, xs, qs = [], [], [], []
    for t, x, q, _, _ in cases:
        x = x if with_positions else None
        try:
            singles.append(lfd.pose_spatial_sampling(t, x, q, delta, lam))
        except DemoError:
            continue
        ts.append(t)
        xs.append(x)
        qs.append(q)
    batched = lfd.pose_spatial_sampling_batch(ts, xs if with_positions else None, qs, delta, lam)
    assert len(batched) == len(singles)
    for single, one in zip(singles, batched, strict=True):
        for name in ("t", "q", "s") + (("x",) if with_positions else ()):
            np.testing.assert_array_equal(getattr(one, name), getattr(single, name))


def test_batch_with_a_recording_of_more_outputs_than_its_window():
    """A recording with more outputs than its batch window (min(n + 1, 1024)) runs again alone: still equal."""
    u = np.linspace(0.0, 12 * np.pi, 3000)
    x = np.column_stack([np.cos(u), np.sin(u), 0.05 * u])
    q = Rotation.from_rotvec(np.column_stack([0 * u, 0 * u, u])).as_quat()
    ts = [np.linspace(0.0, 3.0, 3000), np.linspace(0.0, 1.0, 50)]
    xs, qs = [x, x[:50]], [q, q[:50]]
    singles = [lfd.pose_spatial_sampling(t, xi, qi, 0.01, lam=0.05) for t, xi, qi in zip(ts, xs, qs)]
    assert len(singles[0]) > 3000
    for single, batched in zip(singles, lfd.pose_spatial_sampling_batch(ts, xs, qs, 0.01, lam=0.05), strict=True):
        for name in ("t", "x", "q", "s"):
            np.testing.assert_array_equal(getattr(batched, name), getattr(single, name))


def test_autolab_symbol_17_at_lam_zero_gives_the_position_counts(autolab_recordings):
    """Real recordings with a turning orientation; lam = 0: the position SS counts of test_spatial_sampling."""
    ts = [np.linspace(0, 0.001 * len(x), len(x)) for x in autolab_recordings]
    qs = [Rotation.from_rotvec(20.0 * (x - x[0])).as_quat() for x in autolab_recordings]
    outs = lfd.pose_spatial_sampling_batch(ts, autolab_recordings, qs, 0.001, lam=0.0)
    assert [len(out) for out in outs] == [218, 240, 255, 216, 216, 241]
    # and with lam > 0 the turning adds arc length: more outputs, each step 1 mm +- 1 um in the pose distance
    turning = lfd.pose_spatial_sampling_batch(ts, autolab_recordings, qs, 0.001, lam=0.05)
    for out, count in zip(turning, [218, 240, 255, 216, 216, 241], strict=True):
        assert len(out) > count
        steps = pose_d(out.x[1:], out.q[1:], out.x[:-1], out.q[:-1], 0.05)
        assert np.all(np.abs(steps - 0.001) <= 1e-6 * (1 + 1e-9))


def test_pose_demos_through_sample_set():
    rng = np.random.default_rng(3)
    xs = [np.cumsum(rng.normal(0, 0.01, (n, 3)), axis=0) for n in (40, 55)]
    qs = [Rotation.from_rotvec(np.cumsum(rng.normal(0, 0.05, (len(x), 3)), axis=0)).as_quat() for x in xs]
    demos = lfd.DemoSet.from_arrays(xs, qs=qs, name="pose")
    assert demos.has_orientation and demos[0].q.flags.writeable is False
    sampled = lfd.sample_set(demos, 0.01, lam=0.1)
    assert sampled.meta == {"delta": 0.01, "lam": 0.1} and sampled.has_orientation
    for demo, t, x, q in zip(sampled, [d.t for d in demos], xs, qs, strict=True):
        single = lfd.pose_spatial_sampling(t, x, q, 0.01, 0.1)
        np.testing.assert_array_equal(demo.q, single.q)
        np.testing.assert_array_equal(demo.x, single.x)
        np.testing.assert_allclose(demo.s, np.arange(demo.n_samples) * 0.01)
    with pytest.raises(ValueError, match="carry no orientation"):
        lfd.sample_set(lfd.DemoSet.from_arrays(xs), 0.01, lam=0.1)
    # new samples of another length without new orientations are refused, never silently dropped
    with pytest.raises(DemoError, match="'pose/0': t has 10 samples but q has 40"):
        demos[0].with_data(t=np.arange(10.0), x=np.zeros((10, 3)))
    assert demos[0].with_data(t=np.arange(10.0), x=np.zeros((10, 3)), q=None).q is None


def test_a_set_mixing_demos_with_and_without_orientation_is_refused():
    t = np.linspace(0, 1, 5)
    x = np.outer(t, [1.0, 0, 0])
    posed = lfd.Demo(t, x, label="a", q=np.tile([0, 0, 0, 1.0], (5, 1)))
    with pytest.raises(DemoError, match="'b'.*has no orientation"):
        lfd.DemoSet((posed, lfd.Demo(t, x, label="b")), name="mixed")


def _straight(n=6):
    t = np.linspace(0.0, 1.0, n)
    return t, np.outer(t, [1.0, 0.0, 0.0]), Rotation.from_rotvec(np.outer(t, [0.0, 0.0, 1.0])).as_quat()


@pytest.mark.parametrize(
    ("change", "message"),
    [
        (lambda t, x, q: (t, x, q * 1.01), "q is not unit length"),
        (lambda t, x, q: (t, x, np.where(np.arange(q.size).reshape(q.shape) == 9, np.nan, q)), "q has NaN values"),
        (lambda t, x, q: (t, x, q[:, :3]), r"q must be \(n_samples, 4\)"),
        (lambda t, x, q: (t, x, q[:-1]), "t has 6 samples but q has 5"),
        (lambda t, x, q: (t, x, q[None]), r"q must be \(n_samples, 4\)"),
        (lambda t, x, q: (t[::-1], x, q), "times are not non-decreasing"),
    ],
)
def test_bad_orientations_are_refused_naming_the_demo(change, message):
    t, x, q = change(*_straight())
    before = [None if a is None else np.array(a, copy=True) for a in (t, x, q)]
    with pytest.raises(DemoError, match=f"demo 'Pose/2': {message}"):
        lfd.pose_spatial_sampling(t, x, q, 0.1, lam=1.0, label="Pose/2")
    with pytest.raises(DemoError, match=f"demo 'Pose/2': {message}"):
        lfd.pose_spatial_sampling_batch([_straight()[0], t], [_straight()[1], x], [_straight()[2], q], 0.1, lam=1.0,
                                        labels=["Pose/1", "Pose/2"])
    with pytest.raises(DemoError, match=f"'Pose/2': {message}"):
        lfd.Demo(t, x, label="Pose/2", q=q)
    for array, original in zip((t, x, q), before, strict=True):
        np.testing.assert_array_equal(array, original)


def test_normalize_divides_by_the_norm():
    t, x, q = _straight()
    scaled = q * np.linspace(0.5, 2.0, len(q))[:, None]
    out = lfd.pose_spatial_sampling(t, x, scaled, 0.1, lam=1.0, normalize=True)
    reference = lfd.pose_spatial_sampling(t, x, q, 0.1, lam=1.0)
    np.testing.assert_allclose(out.q, reference.q, atol=1e-15)
    np.testing.assert_allclose(lfd.Demo(t, x, q=scaled, normalize=True).q, q, atol=1e-15)
    with pytest.raises(DemoError, match="zero quaternion at sample 0"):
        lfd.Demo(t, x, q=q * 0.0, normalize=True)


@pytest.mark.parametrize("lam", [-0.1, np.inf, np.nan, "far", None])
def test_bad_lam_is_refused_naming_the_demo(lam):
    t, x, q = _straight()
    with pytest.raises(ValueError, match="demo 'Pose/2': .*lam") as error:
        lfd.pose_spatial_sampling(t, x, q, 0.1, lam=lam, label="Pose/2")
    assert "m/rad" in str(error.value)
    with pytest.raises(ValueError, match="'Pose/2'.*lam"):
        lfd.pose_spatial_sampling_batch([t], [x], [q], 0.1, lam=lam, labels=["Pose/2"])


def test_an_orientation_path_shorter_than_delta_is_refused_naming_the_demo():
    t, _, q = _straight()  # turns 1 rad in all
    with pytest.raises(DemoError, match=r"demo 'Turn/0': the path \(total angle 1 rad.*shorter than delta = 1.5 rad"):
        lfd.pose_spatial_sampling(t, None, q, 1.5, label="Turn/0")
    with pytest.raises(DemoError, match="'Turn/1'.*shorter than delta"):
        lfd.pose_spatial_sampling_batch([t, t], None, [q, q[:1].repeat(6, axis=0)], 0.5, labels=["Turn/0", "Turn/1"])


def test_resampling_a_pose_demo_slerps_its_orientation():
    """A rotation about a fixed axis at a non-uniform rate: the resampled orientation has the closed-form angle."""
    t = np.sort(np.random.default_rng(5).uniform(0, 2, 40))
    t[0], t[-1] = 0.0, 2.0
    t = np.insert(t, 10, t[10])  # a repeated time
    axis = np.array([1.0, 2.0, 2.0]) / 3.0
    angle_at = lambda time: 0.7 * time**2  # noqa: E731 - rad, 2.8 rad at the end
    x = np.outer(t, [0.1, 0.0, 0.0])
    demo = lfd.Demo(t, x, label="turn", q=Rotation.from_rotvec(np.outer(angle_at(t), axis)).as_quat())
    timed = lfd.resample_time(demo, 25)
    # between two knots slerp turns at a constant rate, so the angle is the knots' angles interpolated linearly
    expected = np.interp(timed.t, t, angle_at(t))
    np.testing.assert_allclose(Rotation.from_quat(timed.q).as_rotvec() @ axis, expected, atol=1e-9)
    spaced = lfd.resample_arc_length(demo, 30)
    np.testing.assert_allclose(Rotation.from_quat(spaced.q).as_rotvec() @ axis, np.interp(spaced.t, t, angle_at(t)),
                               atol=1e-9)
    assert timed.q.shape == (25, 4) and spaced.q.shape == (30, 4)
