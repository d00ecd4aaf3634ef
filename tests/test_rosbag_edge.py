"""ROS bags whose header stamps or messages used to give wrong data without an error (bags written by rosbags' own
writer, as in test_rosbag.py). Oracles: the written positions and stamps, the recording's known motion intervals,
scipy's Rotation for the /tf chain, and the messages' text."""

from __future__ import annotations

import warnings

import numpy as np
import pytest

from lfd.datasets import BagError, load_rosbag
from test_rosbag import WORLD_BASE, _messages, _recording, _store, write_bag


@pytest.fixture(scope="module")
def recording():
    return _recording()


def _loaded(*args, **kwargs):
    """load_rosbag's demos and the warnings it gave, as text."""
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        demos = load_rosbag(*args, **kwargs)
    return demos, [str(warning.message) for warning in caught]


def test_tf_chain_with_zero_stamps_and_two_moving_edges(tmp_path, recording):
    """base -> link and link -> tool both move: both fall back to receive times, one clock, the true pose."""
    x, _, received, _ = recording
    n = 450
    topics = _messages(_store(2), x[:n], np.zeros(n, dtype=np.int64))
    bag = write_bag(tmp_path / "tf_unstamped", {"/tf": topics["/tf"], "/tf_static": topics["/tf_static"]}, received)
    demos, caught = _loaded(bag, "/tf", frame="world", child_frame="tool", group_by="bag")
    translation, rotation = WORLD_BASE
    np.testing.assert_allclose(demos[0].x, rotation.apply(x[:n]) + translation, rtol=0, atol=1e-12)
    np.testing.assert_allclose(demos[0].t, (received[:n] - received[0]) / 1e9, rtol=0, atol=1e-9)
    assert caught == [f"rosbag {bag}, topic '/tf': header stamps are zero on edge(s) base -> link, link -> tool of "
                      "the chain world -> tool; every edge of this bag's chain uses the bag's receive times"]
    assert demos.meta["time_source"] == "receive"


@pytest.mark.parametrize("group_by", ["bag", "pause"])
def test_only_the_first_stamps_zero(tmp_path, recording, group_by):
    """A publisher that filled its stamps late: the bag falls back to receive times, with a warning that says so."""
    x, stamps, received, motions = recording
    late = stamps.copy()
    late[:5] = 0
    bag = write_bag(tmp_path / "late", {"/ee_pose": _messages(_store(2), x, late)["/ee_pose"]}, received)
    demos, caught = _loaded(bag, "/ee_pose", group_by=group_by)
    assert caught == [f"rosbag {bag}, topic '/ee_pose': header stamps are zero for 5 of {len(x)} messages (first at "
                      "message 0); this bag uses the bag's receive times (stamps='receive' for every bag)"]
    if group_by == "bag":
        np.testing.assert_allclose(demos[0].t, (received - received[0]) / 1e9, rtol=0, atol=1e-9)
        assert demos[0].duration == pytest.approx((received[-1] - received[0]) / 1e9, abs=1e-9)
    else:  # the three motions, every sample of each kept
        assert len(demos) == len(motions)
        for demo, source in zip(demos, demos.meta["sources"], strict=True):
            first = int(np.searchsorted(received, round(source["start"] * 1e9) - 1000))
            np.testing.assert_array_equal(demo.x, x[first:first + demo.n_samples])
            np.testing.assert_allclose(demo.t, (received[first:first + demo.n_samples] - received[first]) / 1e9,
                                       rtol=0, atol=1e-9)


def test_a_folder_where_one_bag_has_zero_stamps(tmp_path, recording):
    """Only that bag switches, and the warning names it alone."""
    x, stamps, received, _ = recording
    folder = tmp_path / "folder"
    folder.mkdir()
    good = write_bag(folder / "a_stamped", {"/ee_pose": _messages(_store(2), x, stamps)["/ee_pose"]}, received)
    zero = write_bag(folder / "b_unstamped",
                     {"/ee_pose": _messages(_store(2), x, np.zeros(len(x), dtype=np.int64))["/ee_pose"]}, received)
    demos, caught = _loaded(folder, "/ee_pose", group_by="bag")
    assert len(caught) == 1 and str(zero) in caught[0] and str(good) not in caught[0]
    assert "header stamps are all zero" in caught[0]
    np.testing.assert_allclose(demos[0].t, (stamps - stamps[0]) / 1e9, rtol=0, atol=1e-9)
    np.testing.assert_allclose(demos[1].t, (received - received[0]) / 1e9, rtol=0, atol=1e-9)
    assert [source["time_source"] for source in demos.meta["sources"]] == ["header", "receive"]
    assert demos.meta["time_source"] == "mixed"


def _corrupt_bag(path, recording):
    """A ROS 2 bag of 50 PoseStamped messages, the 20th replaced by 7 bytes that are no CDR PoseStamped."""
    from rosbags.rosbag2 import Writer

    x, stamps, received, _ = recording
    store = _store(2)
    messages = _messages(store, x[:50], stamps[:50])["/ee_pose"][1]
    with Writer(path, version=9) as writer:
        connection = writer.add_connection("/ee_pose", "geometry_msgs/msg/PoseStamped", typestore=store)
        for i, message in messages:
            data = b"\x00\x01\x00\x00\x07\x00\x00" if i == 20 else store.serialize_cdr(message, connection.msgtype)
            writer.write(connection, int(received[i]), data)
    return path


def test_a_corrupt_message_names_bag_and_topic(tmp_path, recording, capsys):
    bag = _corrupt_bag(tmp_path / "corrupt", recording)
    with pytest.raises(BagError, match=rf"^rosbag {bag}, topic '/ee_pose': a message cannot be read \("):
        load_rosbag(bag, "/ee_pose")
    from lfd.cli import export_main

    with pytest.raises(SystemExit) as exit_:
        export_main(["rosbag", str(bag), str(tmp_path / "out"), "--topic", "/ee_pose"])
    err = capsys.readouterr().err
    assert exit_.value.code == 2
    assert err.startswith(f"lfd-export: rosbag {bag}, topic '/ee_pose': a message cannot be read") and \
        err.count("\n") == 1
    assert not (tmp_path / "out").exists()


# ------------------------------------------------------------------------------------ pauses under sensor noise

PAUSE_RATE, PAUSE_REST, HESITATION = 100, 1.0, 0.6


def _noisy_recording(seed: int, noise: float):
    """Three motions (the helix there, back, there; 2 s minimum jerk) between 1 s rests, the second one stopping for
    0.6 s halfway (a hesitation, inside its demonstration), plus Gaussian noise of ``noise`` m per axis. Returns
    t (n,), x (n, 3) and the sample intervals [begin, end] of the three motions, hesitation included."""
    rng = np.random.default_rng(seed)
    tau = np.linspace(0.0, 1.0, 200)
    phase = 10 * tau**3 - 15 * tau**4 + 6 * tau**5
    rest, pieces, motions, n = int(PAUSE_REST * PAUSE_RATE), [], [], 0
    for direction in (1, -1, 1):
        angle = np.pi * (phase if direction > 0 else 1 - phase)
        stretch = np.column_stack([0.1 * np.cos(angle), 0.1 * np.sin(angle), 0.05 * angle / np.pi])
        if direction < 0:
            stretch = np.concatenate([stretch[:100], np.repeat(stretch[100:101], int(HESITATION * PAUSE_RATE), 0),
                                      stretch[100:]])
        pieces += [np.repeat(stretch[:1], rest, 0), stretch]
        motions.append((n + rest, n + rest + len(stretch) - 1))
        n += rest + len(stretch)
    pieces.append(np.repeat(pieces[-1][-1:], rest, 0))
    x = np.concatenate(pieces)
    return np.arange(len(x)) / PAUSE_RATE, x + rng.normal(0.0, noise, x.shape), motions


@pytest.mark.parametrize("noise", [0.0, 2e-4, 3e-4])
def test_a_hesitation_stays_inside_its_demonstration_under_noise(noise):
    """100 seeded recordings each: three demos at the default pause settings, each the whole of one motion."""
    from lfd.datasets.rosbag import _pause_segments

    defaults = load_rosbag.__kwdefaults__
    for seed in range(100 if noise else 3):
        t, x, motions = _noisy_recording(seed, noise)
        segments = _pause_segments(t, x, defaults["pause_duration"], defaults["pause_distance"], f"seed {seed}")
        assert len(segments) == 3, (seed, segments)
        for segment, (begin, end) in zip(segments, motions, strict=True):
            # the whole motion but its first and last millimetre (0.15 s of the minimum-jerk start and stop)
            assert segment.start <= begin + 30 and segment.stop - 1 >= end - 30
            assert segment.start >= begin - PAUSE_RATE // 2 and segment.stop - 1 <= end + PAUSE_RATE // 2


def test_noise_too_large_for_the_pause_distance_warns():
    from lfd.datasets.rosbag import _pause_segments

    t, x, _ = _noisy_recording(0, 3e-3)
    with pytest.warns(UserWarning, match=r"noisy: sensor noise of about 0\.00[23]\d* per axis is too large for "
                                         r"pause_distance=0\.001 .* raise pause_distance to"):
        _pause_segments(t, x, 1.0, 1e-3, "noisy")


def test_a_noisy_bag_splits_into_its_three_motions(tmp_path, recording):
    """Through load_rosbag: the test_rosbag recording with 0.3 mm of noise per axis, default pause settings."""
    x, stamps, received, motions = recording
    noisy = x + np.random.default_rng(7).normal(0.0, 3e-4, x.shape)
    bag = write_bag(tmp_path / "noisy", {"/ee_pose": _messages(_store(2), noisy, stamps)["/ee_pose"]}, received)
    demos = load_rosbag(bag, "/ee_pose")
    seconds = (stamps - stamps[0]) / 1e9
    assert len(demos) == 3
    for source, (begin, end) in zip(demos.meta["sources"], motions, strict=True):
        start, stop = source["start"] - stamps[0] / 1e9, source["end"] - stamps[0] / 1e9
        assert begin - 0.5 <= start <= begin + 0.3 and end - 0.3 <= stop <= end + 0.5
    assert seconds[-1] > 0
