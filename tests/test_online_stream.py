"""Streaming spatial sampling (lfd.online.stream) against the batch kernels: the oracle is lfd.spatial_sampling and
lfd.pose_spatial_sampling with include_end=True on the same recording (the batch is tested against the paper and the
authors' script in test_spatial_sampling.py and test_oracles.py); equality is bit for bit."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import lfd
from lfd.datasets import load_lasa, make_comanipulation
from lfd.online import PoseStream, SpatialStream


def _joined(outputs):
    """The pushes' outputs of one recording, end to end (t, x or None, q or None, s)."""
    t = np.concatenate([out.t for out in outputs])
    s = np.concatenate([out.s for out in outputs])
    x = None if outputs[0].x is None else np.concatenate([out.x for out in outputs])
    q = np.concatenate([out.q for out in outputs]) if hasattr(outputs[0], "q") else None
    return t, x, q, s


def _assert_same(batch, outputs):
    t, x, q, s = _joined(outputs)
    assert t.shape == batch.t.shape
    assert np.array_equal(t, batch.t) and np.array_equal(s, batch.s)
    assert (x is None and batch.x is None) or np.array_equal(x, batch.x)
    if q is not None:
        assert np.array_equal(q, batch.q)


def _stream_one_by_one(stream, t, x):
    return [stream.push(float(t[i]), x[i]) for i in range(t.shape[0])] + [stream.finish()]


def _stream_chunks(stream, t, x, cuts):
    edges = [0, *sorted(set(cuts)), t.shape[0]]
    return [stream.push(t[a:b], x[a:b]) for a, b in zip(edges, edges[1:], strict=False)] + [stream.finish()]


@pytest.mark.parametrize("delta", [1e-3, 1e-2])
def test_autolab_stream_equals_batch(autolab_recordings, delta):
    for x in autolab_recordings:
        t = np.arange(x.shape[0]) / 1000.0
        batch = lfd.spatial_sampling(t, x, delta, include_end=True)
        _assert_same(batch, _stream_one_by_one(SpatialStream(3, delta), t, x))
        _assert_same(batch, _stream_chunks(SpatialStream(3, delta), t, x, [1, 777, 778, 5000]))


def test_lasa_stream_equals_batch_on_every_shape():
    for demos in load_lasa():
        assert len(demos) == 7
        stream = SpatialStream(2, 0.01)
        for demo in demos:
            stream.reset()  # one stream, a new demonstration each time
            batch = lfd.spatial_sampling(demo.t, demo.x, 0.01, include_end=True)
            _assert_same(batch, _stream_one_by_one(stream, demo.t, demo.x))


@pytest.mark.parametrize(("delta", "lam", "with_positions"), [(0.005, 0.1, True), (0.01, 0.0, True), (0.02, None, False)])
def test_pose_stream_equals_batch_on_synthetic_poses(delta, lam, with_positions):
    for demo in make_comanipulation(n_demos=3, n_samples=600, orientation="sweep", seed=1):
        x = demo.x if with_positions else None
        batch = lfd.pose_spatial_sampling(demo.t, x, demo.q, delta, lam, include_end=True)
        stream = PoseStream(3 if with_positions else 0, delta, lam)
        outputs = [stream.push(float(demo.t[i]), None if x is None else x[i], demo.q[i]) for i in range(demo.n_samples)]
        _assert_same(batch, [*outputs, stream.finish()])


@pytest.mark.parametrize("first", ["pose", "positions"])
def test_either_stream_made_first_in_a_process_leaves_the_other_whole(monkeypatch, first):
    """A process's first stream builds only its own compiled entry points; the other kind, made next, builds its
    own (a pose stream made first once left the position stream without any: KeyError)."""
    import lfd.online.stream as stream_module

    monkeypatch.setattr(stream_module, "_ENTRIES", {})  # as in a fresh process
    demo = make_comanipulation(n_demos=1, n_samples=300, orientation="sweep", seed=2)[0]
    makers = {"pose": lambda: PoseStream(3, 0.01, 0.1), "positions": lambda: SpatialStream(3, 0.01)}
    streams = {name: makers[name]() for name in (first, *(name for name in makers if name != first))}
    _assert_same(lfd.pose_spatial_sampling(demo.t, demo.x, demo.q, 0.01, 0.1, include_end=True),
                 [streams["pose"].push(demo.t, demo.x, demo.q), streams["pose"].finish()])
    _assert_same(lfd.spatial_sampling(demo.t, demo.x, 0.01, include_end=True),
                 [streams["positions"].push(demo.t, demo.x), streams["positions"].finish()])


def _recording(seed, n_samples, n_dims, pause_every):
    """A random walk with pauses (repeated positions) and uneven, strictly increasing times."""
    rng = np.random.default_rng(seed)
    steps = rng.normal(size=(n_samples, n_dims)) * rng.uniform(0.001, 0.05, size=(n_samples, 1))
    steps[::pause_every] = 0.0
    t = np.cumsum(rng.uniform(1e-4, 2e-3, size=n_samples))
    return t, np.cumsum(steps, axis=0)


@settings(max_examples=60, deadline=None)
@given(seed=st.integers(0, 2**31), n_samples=st.integers(2, 400), n_dims=st.integers(1, 5),
       pause_every=st.integers(2, 9), delta=st.sampled_from([0.003, 0.02, 0.1]),
       cuts=st.lists(st.integers(0, 400), max_size=8))
def test_property_random_chunks_equal_batch(seed, n_samples, n_dims, pause_every, delta, cuts):
    t, x = _recording(seed, n_samples, n_dims, pause_every)
    outputs = _stream_chunks(SpatialStream(n_dims, delta), t, x, [c for c in cuts if 0 < c < n_samples])
    try:
        batch = lfd.spatial_sampling(t, x, delta, include_end=True)
    except lfd.DemoError:  # shorter than delta: the stream gives nothing, and no error
        assert sum(len(out) for out in outputs) == 0
        return
    _assert_same(batch, outputs)


@settings(max_examples=30, deadline=None)
@given(seed=st.integers(0, 2**31), n_samples=st.integers(2, 200), delta=st.sampled_from([0.01, 0.05]),
       cuts=st.lists(st.integers(0, 200), max_size=6))
def test_property_pose_random_chunks_equal_batch(seed, n_samples, delta, cuts):
    from scipy.spatial.transform import Rotation

    t, x = _recording(seed, n_samples, 3, 4)
    rng = np.random.default_rng(seed + 1)
    q = (Rotation.from_rotvec(np.cumsum(rng.normal(scale=0.05, size=(n_samples, 3)), axis=0))).as_quat()
    edges = [0, *sorted({c for c in cuts if 0 < c < n_samples}), n_samples]
    stream = PoseStream(3, delta, lam=0.1)
    outputs = [stream.push(t[a:b], x[a:b], q[a:b]) for a, b in zip(edges, edges[1:], strict=False)]
    outputs.append(stream.finish())
    try:
        batch = lfd.pose_spatial_sampling(t, x, q, delta, 0.1, include_end=True)
    except lfd.DemoError:
        assert sum(len(out) for out in outputs) == 0
        return
    _assert_same(batch, outputs)


@pytest.mark.parametrize(("bad_t", "bad_x", "problem"), [
    (0.0105, None, "not after"),  # out of order
    (0.011, None, "not after"),  # a duplicate stamp
    (float("nan"), None, "time is NaN"),
    (0.0115, [np.nan, 0.0, 0.0], "value is NaN"),
    (0.0115, [np.inf, 0.0, 0.0], "value is NaN or infinite"),
])
def test_bad_sample_is_refused_and_the_stream_goes_on(bad_t, bad_x, problem):
    t = np.arange(40) / 1000.0
    x = np.column_stack([np.linspace(0.0, 0.2, 40), np.zeros(40), np.zeros(40)])
    stream = SpatialStream(3, 0.01)
    outputs = [stream.push(float(t[i]), x[i]) for i in range(12)]
    with pytest.raises(lfd.DemoError, match=rf"sample 12 .*{problem}"):
        stream.push(bad_t, np.asarray(bad_x if bad_x is not None else x[11] + 0.001))
    with pytest.raises(lfd.DemoError, match=r"sample 13 "):  # refused one at a time, each counted
        stream.push(bad_t, np.asarray(bad_x if bad_x is not None else x[11] + 0.001))
    outputs += [stream.push(float(t[i]), x[i]) for i in range(12, 40)] + [stream.finish()]
    _assert_same(lfd.spatial_sampling(t, x, 0.01, include_end=True), outputs)


def test_chunk_with_a_bad_sample_is_refused_whole():
    t = np.arange(40) / 1000.0
    x = np.column_stack([np.linspace(0.0, 0.2, 40), np.zeros(40), np.zeros(40)])
    stream = SpatialStream(3, 0.01)
    first = stream.push(t[:10], x[:10])
    bad = x[10:20].copy()
    bad[4, 1] = np.nan
    with pytest.raises(lfd.DemoError, match=r"sample 14 .*NaN"):
        stream.push(t[10:20], bad)
    _assert_same(lfd.spatial_sampling(t, x, 0.01, include_end=True), [first, stream.push(t[10:], x[10:]), stream.finish()])


def test_non_unit_quaternion_is_refused():
    stream = PoseStream(0, 0.1)
    stream.push(0.0, None, np.array([0.0, 0.0, 0.0, 1.0]))
    with pytest.raises(lfd.DemoError, match=r"sample 1 .*not unit"):
        stream.push(0.001, None, np.array([0.0, 0.0, 0.5, 1.0]))
    assert stream.n_outputs == 1


def test_a_stream_that_never_moves_gives_nothing():
    stream = SpatialStream(2, 0.01)
    outputs = [stream.push(i / 1000.0, np.array([0.3, -0.1])) for i in range(500)]
    assert all(len(out) == 0 for out in outputs) and len(stream.finish()) == 0


def test_reset_starts_a_new_demonstration():
    first, second = load_lasa(["Angle"])[0][:2]
    stream = SpatialStream(2, 0.02)
    _stream_one_by_one(stream, first.t, first.x)
    stream.reset()
    assert stream.n_outputs == 0
    # the second demo's times start again from 0: accepted after a reset, refused without one
    _assert_same(lfd.spatial_sampling(second.t, second.x, 0.02, include_end=True),
                 _stream_one_by_one(stream, second.t, second.x))


def test_lists_and_strided_rows_give_the_same_outputs():
    demo = load_lasa(["Angle"])[0][0]
    batch = lfd.spatial_sampling(demo.t, demo.x, 0.02, include_end=True)
    strided = np.asfortranarray(demo.x)  # its rows are not contiguous
    stream = SpatialStream(2, 0.02)
    outputs = [stream.push(demo.t[i], demo.x[i].tolist() if i % 2 else strided[i]) for i in range(demo.n_samples)]
    _assert_same(batch, [*outputs, stream.finish()])
