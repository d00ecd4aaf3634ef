"""Spatial sampling: the invariants of SPEC §2 as properties, and the AutoLab case the authors' script gets wrong."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

import lfd
from lfd import DemoError

PROPERTY = settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow])


@st.composite
def paths(draw, max_vertices: int = 25):
    """A polyline (n, d), a step that leaves the start ball, and a timing law for it."""
    n_dims = draw(st.integers(1, 3))
    n_vertices = draw(st.integers(2, max_vertices))
    vertices = draw(
        arrays(np.float64, (n_vertices, n_dims), elements=st.floats(-10, 10, allow_nan=False, allow_subnormal=False))
    )
    # generic position: SS is discontinuous where a vertex lies exactly delta from an output (a tie between
    # emitting it and missing it by a rounding error); hypothesis' round numbers hit ties, real data does not
    vertices = vertices + np.random.default_rng(draw(st.integers(0, 2**32 - 1))).normal(0, 1e-3, vertices.shape)
    reach = np.linalg.norm(vertices - vertices[0], axis=1).max()
    if reach < 1e-3:
        vertices[-1] += 1.0
        reach = np.linalg.norm(vertices - vertices[0], axis=1).max()
    delta = draw(st.floats(0.01, 0.9)) * reach * (1 + np.sqrt(2) * 1e-7)
    steps = draw(arrays(np.float64, n_vertices - 1, elements=st.floats(0, 5, allow_nan=False, allow_subnormal=False)))
    t = np.concatenate([[0.0], np.cumsum(steps)])
    return t, vertices, delta


def replay(t, vertices, rng):
    """The same polyline with another timing law: extra samples on the segments, pauses, new times."""
    points = [vertices[0]]
    for start, stop in zip(vertices[:-1], vertices[1:], strict=True):
        for fraction in np.sort(rng.uniform(0, 1, rng.integers(0, 6))):
            points.append(start + fraction * (stop - start))
        points.append(stop)
        points.extend([stop] * int(rng.integers(0, 4)))  # a pause: the hand stops on the vertex
    x = np.array(points)
    dt = rng.exponential(1.0, len(x) - 1) * rng.choice([0.0, 0.1, 1.0, 10.0], len(x) - 1)
    return np.concatenate([[0.0], np.cumsum(dt)]), x


def distance_to_polyline(points, vertices):
    """Distance of each point (k, d) to the polyline through ``vertices`` (n, d)."""
    start, stop = vertices[:-1], vertices[1:]
    seg = stop - start
    length_sq = np.maximum((seg**2).sum(axis=1), 1e-300)
    rel = points[:, None, :] - start[None]
    fraction = np.clip((rel * seg[None]).sum(axis=2) / length_sq[None], 0, 1)
    nearest = start[None] + fraction[..., None] * seg[None]
    return np.linalg.norm(points[:, None, :] - nearest, axis=2).min(axis=1)


@PROPERTY
@given(paths())
def test_points_are_delta_apart(case):
    t, x, delta = case
    out = lfd.spatial_sampling(t, x, delta)
    steps = np.linalg.norm(np.diff(out.x, axis=0), axis=1)
    assert np.all(np.abs(steps - delta) <= delta * 1e-3 * (1 + 1e-9) + 1e-12)


@PROPERTY
@given(paths())
def test_points_lie_on_the_polyline(case):
    t, x, delta = case
    out = lfd.spatial_sampling(t, x, delta)
    assert distance_to_polyline(out.x, x).max() <= 1e-9 * (1 + np.abs(x).max())


@PROPERTY
@given(paths())
def test_times_do_not_decrease_and_arc_length_counts_steps(case):
    t, x, delta = case
    out = lfd.spatial_sampling(t, x, delta)
    assert np.all(np.diff(out.t) >= 0)
    assert out.t[0] == t[0] and np.array_equal(out.x[0], x[0])
    # s is the arc length of the output curve: it starts at 0 and each step is the chord, within the tolerance
    assert out.s[0] == 0.0
    steps = np.linalg.norm(np.diff(out.x, axis=0), axis=1)
    np.testing.assert_allclose(np.diff(out.s), steps, rtol=0, atol=delta * 1e-3 * (1 + 1e-9) + 1e-12)


@PROPERTY
@given(paths())
def test_point_count_is_bounded_by_path_length(case):
    t, x, delta = case
    out = lfd.spatial_sampling(t, x, delta)
    length = np.linalg.norm(np.diff(x, axis=0), axis=1).sum()
    # chords between consecutive outputs are at least delta - tolerance and cover at most the path's length
    assert (len(out) - 1) * delta * (1 - 1e-3) <= length * (1 + 1e-12)


@PROPERTY
@given(paths(), st.integers(0, 2**32 - 1))
def test_output_ignores_pauses(case, seed):
    """Same samples, pauses inserted and times changed: the points are exactly the same."""
    t, x, delta = case
    rng = np.random.default_rng(seed)
    repeats = rng.integers(1, 5, len(x))
    paused_x = np.repeat(x, repeats, axis=0)
    paused_t = np.concatenate([[0.0], np.cumsum(rng.exponential(1.0, len(paused_x) - 1))])
    base, paused = lfd.spatial_sampling(t, x, delta), lfd.spatial_sampling(paused_t, paused_x, delta)
    np.testing.assert_array_equal(paused.x, base.x)


@PROPERTY
@given(paths(), st.integers(0, 2**32 - 1))
def test_output_ignores_the_timing_law(case, seed):
    """The same path replayed with another timing law, pauses included, gives the same SS output."""
    t, x, delta = case
    replay_t, replay_x = replay(t, x, np.random.default_rng(seed))
    base = lfd.spatial_sampling(t, x, delta, tolerance=0.0)
    other = lfd.spatial_sampling(replay_t, replay_x, delta, tolerance=0.0)
    assert len(other) == len(base)
    np.testing.assert_allclose(other.x, base.x, atol=1e-9 * (1 + np.abs(x).max()))


def test_output_ignores_the_timing_law_within_the_tolerance():
    """A smooth curve sampled with two very different timing laws (pauses, speed changes), default tolerance."""
    def curve(u):
        return np.stack([np.cos(3 * u) * (1 + u), np.sin(2 * u), 0.5 * u], axis=1)

    rng = np.random.default_rng(7)
    u_slow = np.linspace(0, 2, 40_000)
    speed = np.abs(np.sin(np.linspace(0, 9, 30_000))) ** 3 * (rng.uniform(0, 1, 30_000) > 0.3)
    u_jerky = 2 * np.cumsum(speed) / speed.sum()
    delta = 0.01
    a = lfd.spatial_sampling(np.arange(len(u_slow)) * 1e-3, curve(u_slow), delta)
    b = lfd.spatial_sampling(np.arange(len(u_jerky)) * 1e-3, curve(u_jerky), delta)
    assert abs(len(a) - len(b)) <= 1
    n = min(len(a), len(b))
    # both lie on (almost) the same curve, one step of chord every delta: they agree far below delta
    assert np.linalg.norm(a.x[:n] - b.x[:n], axis=1).max() < 0.05 * delta


def test_include_end_appends_the_last_sample():
    x = np.array([[0.0, 0.0], [1.05, 0.0]])
    out = lfd.spatial_sampling([0.0, 1.0], x, 0.5, include_end=True)
    np.testing.assert_allclose(out.x, [[0, 0], [0.5, 0], [1.0, 0], [1.05, 0]])
    np.testing.assert_allclose(out.s, [0, 0.5, 1.0, 1.05])
    np.testing.assert_allclose(out.t, [0, 0.5 / 1.05, 1.0 / 1.05, 1.0])
    assert len(lfd.spatial_sampling([0.0, 1.0], x, 0.5)) == 3


@PROPERTY
@given(paths(), st.floats(-10, 10, allow_nan=False, allow_subnormal=False))
def test_a_constant_extra_coordinate_changes_nothing(case, value):
    """A constant coordinate adds exactly zero to every distance, so the outputs keep their bits. Three dimensions run
    the compiled form with the point in registers, the others the form with an array: 2-D paths padded to 3-D check
    the first against the second, 3-D paths padded to 4-D the second against the first."""
    t, x, delta = case
    base = lfd.spatial_sampling(t, x, delta, include_end=True)
    wider = lfd.spatial_sampling(t, np.column_stack([x, np.full(len(x), value)]), delta, include_end=True)
    np.testing.assert_array_equal(wider.x[:, :-1], base.x)
    np.testing.assert_array_equal(wider.x[:, -1], np.full(len(base), value))
    np.testing.assert_array_equal(wider.t, base.t)
    np.testing.assert_array_equal(wider.s, base.s)


@PROPERTY
@given(st.lists(paths(max_vertices=12), min_size=1, max_size=6))
def test_batch_equals_one_by_one(cases):
    dims = cases[0][1].shape[1]
    cases = [case for case in cases if case[1].shape[1] == dims]
    delta = min(case[2] for case in cases)
    singles, ts, xs = [], [], []
    for t, x, _ in cases:
        try:
            singles.append(lfd.spatial_sampling(t, x, delta))
        except DemoError:
            continue
        ts.append(t)
        xs.append(x)
    for single, batched in zip(singles, lfd.spatial_sampling_batch(ts, xs, delta), strict=True):
        np.testing.assert_array_equal(batched.x, single.x)
        np.testing.assert_array_equal(batched.t, single.t)


def test_batch_with_a_recording_of_more_outputs_than_its_window():
    """Each recording of a batch has room for min(n + 1, 1024) outputs; one with more (a long helix at a small step)
    runs again alone, growing: the batch still equals one by one, the long one's end included."""
    u = np.linspace(0.0, 12 * np.pi, 3000)
    helix = np.column_stack([np.cos(u), np.sin(u), 0.05 * u])
    short = helix[:50]
    ts = [np.linspace(0.0, 3.0, 3000), np.linspace(0.0, 1.0, 50)]
    delta = 0.01  # the helix is ~38 long: ~3,800 outputs, over its window of 1,024
    singles = [lfd.spatial_sampling(t, x, delta, include_end=True) for t, x in zip(ts, [helix, short])]
    assert len(singles[0]) > 3000
    for single, batched in zip(singles, lfd.spatial_sampling_batch(ts, [helix, short], delta, include_end=True)):
        for name in ("t", "x", "s"):
            np.testing.assert_array_equal(getattr(batched, name), getattr(single, name))


def test_read_only_unaligned_and_integer_inputs_give_the_output_of_a_plain_copy(autolab_recordings):
    """The single call runs its compiled pass past numba's dispatcher, for float64 C arrays: read-only and unaligned
    arrays (a Parquet column, a byte buffer) and integer ones must read as a plain float64 copy does."""
    x = autolab_recordings[0]
    t = np.arange(len(x)) * 1e-3
    expected = lfd.spatial_sampling(t.copy(), x.copy(), 0.001)
    read_only_t, read_only_x = t.copy(), x.copy()
    read_only_t.flags.writeable = read_only_x.flags.writeable = False
    raw = np.zeros(x.nbytes + 1, dtype=np.uint8)
    unaligned_x = np.ndarray(x.shape, dtype=np.float64, buffer=raw[1:].data)
    unaligned_x[...] = x
    assert not unaligned_x.flags.aligned
    for inputs in ((read_only_t, read_only_x), (t, unaligned_x), (t, np.asfortranarray(x)), (list(t), x.tolist())):
        out = lfd.spatial_sampling(*inputs, 0.001)
        for name in ("t", "x", "s"):
            np.testing.assert_array_equal(getattr(out, name), getattr(expected, name))
    counts = np.arange(40).reshape(20, 2) * 3  # integers: sampled as the same floats
    np.testing.assert_array_equal(lfd.spatial_sampling(np.arange(20), counts, 2.5).x,
                                  lfd.spatial_sampling(np.arange(20.0), counts.astype(float), 2.5).x)


def test_autolab_symbol_17_at_one_millimetre(autolab_recordings):
    """delta = 1e-3 m on metre data: the case the authors' Python script gets wrong and their MATLAB gets right."""
    delta = 0.001
    counts = []
    for x in autolab_recordings:
        t = np.linspace(0, 0.001 * len(x), len(x))
        out = lfd.spatial_sampling(t, x, delta, tolerance=delta * 1e-3)
        steps = np.linalg.norm(np.diff(out.x, axis=0), axis=1)
        assert np.all(np.abs(steps - delta) <= delta * 1e-3 * (1 + 1e-9))
        assert np.all(np.diff(out.t) >= 0)
        assert distance_to_polyline(out.x, x).max() < 1e-12
        counts.append(len(out))
    # source: the plain-Python transcription of Algorithm 1 (tests/oracles/spatial_sampling.py, from SPEC §2);
    # tests/test_oracles.py checks that it gives these counts and lfd the same points
    assert counts == [218, 240, 255, 216, 216, 241]


def test_sample_set_keeps_names_and_carries_arc_length(autolab_recordings):
    demos = lfd.DemoSet.from_arrays(autolab_recordings, name="17")
    sampled = lfd.sample_set(demos, 0.01)
    assert sampled.name == "17" and len(sampled) == 6 and sampled.meta["delta"] == 0.01
    for demo, original in zip(sampled, demos, strict=True):
        assert demo.label == original.label
        assert demo.s[0] == 0.0  # arc length: each step the chord between consecutive points, within gamma
        np.testing.assert_allclose(np.diff(demo.s), np.linalg.norm(np.diff(demo.x, axis=0), axis=1), atol=1e-5)


@pytest.mark.parametrize(
    ("t", "x", "delta", "message"),
    [
        ([0.0, 1.0, 2.0], [[0, 0], [np.nan, 1], [2, 2]], 0.1, "NaN"),
        ([0.0, 1.0, 2.0], [[0, 0], [np.inf, 1], [2, 2]], 0.1, "infinite"),
        ([0.0], [[0, 0]], 0.1, "at least 2"),
        ([0.0, 2.0, 1.0], [[0, 0], [1, 1], [2, 2]], 0.1, "non-decreasing"),
        ([0.0, 1.0], [[0, 0], [1, 1], [2, 2]], 0.1, "2 samples but x has 3"),
        ([0.0, 1.0, 2.0], [[0, 0], [1, 1], [2, 2]], 0.0, "delta must be positive"),
        ([0.0, 1.0, 2.0], [[0, 0], [1, 1], [2, 2]], -1.0, "delta must be positive"),
        ([0.0, 1.0, 2.0], [[0, 0], [1, 1], [2, 2]], np.nan, "delta must be positive"),
        ([0.0, 1.0, 2.0], [[0, 0], [0.1, 0], [0.2, 0]], 0.5, "shorter than delta"),
    ],
)
def test_bad_input_names_the_demo_and_the_problem(t, x, delta, message):
    t, x = np.array(t), np.array(x, dtype=float)
    t_before, x_before = t.copy(), x.copy()
    with pytest.raises(ValueError, match=message) as error:
        lfd.spatial_sampling(t, x, delta, label="Angle/3")
    if "delta must" not in message:
        assert "Angle/3" in str(error.value)
    np.testing.assert_array_equal(t, t_before)
    np.testing.assert_array_equal(x, x_before)


def test_batch_names_the_bad_demo():
    xs = [np.array([[0.0, 0.0], [1.0, 0.0]]), np.array([[0.0, 0.0], [0.01, 0.0]])]
    with pytest.raises(DemoError, match="'Worm/1'.*shorter than delta"):
        lfd.spatial_sampling_batch([[0, 1], [0, 1]], xs, 0.1, labels=["Worm/0", "Worm/1"])
    with pytest.raises(DemoError, match="'Worm/1': x has NaN values"):
        lfd.spatial_sampling_batch([[0, 1], [0, 1]], [xs[0], xs[1] * np.nan], 0.1, labels=["Worm/0", "Worm/1"])
    with pytest.raises(DemoError, match="'Worm/0': times are not non-decreasing"):
        lfd.spatial_sampling_batch([[1, 0], [0, 1]], xs, 0.1, labels=["Worm/0", "Worm/1"])
    with pytest.raises(DemoError, match="'b': 3 dimensions"):
        lfd.spatial_sampling_batch([[0, 1], [0, 1]], [np.zeros((2, 2)) + [[0, 0], [1, 1]], np.eye(2, 3)], 0.1,
                                   labels=["a", "b"])
