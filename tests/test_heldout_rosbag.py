"""ROS bags where the answer is known sample for sample: a pause split's first sample, and a folder of bags of which
only some carry header stamps.

Bags are written with rosbags' own ROS 2 writer (geometry_msgs/PointStamped), no mocks. Oracles: the samples the test
wrote, their header stamps and receive times, and the split rule of lfd.datasets.rosbag: the stretch after a pause
ends at the first sample within ``pause_distance`` of the rest, and the stretch after it starts at the last such sample.
"""

from __future__ import annotations

import warnings

import numpy as np

from lfd.datasets import load_rosbag

START_NS = 1_700_000_000 * 10**9
RATE = 100


def _write(path, x, stamps, received):
    from rosbags.rosbag2 import Writer
    from rosbags.typesys import Stores, get_typestore

    store = get_typestore(Stores.ROS2_HUMBLE)
    types = store.types
    with Writer(path, version=9) as writer:
        connection = writer.add_connection("/tip", "geometry_msgs/msg/PointStamped", typestore=store)
        for i in range(len(x)):
            stamp = types["builtin_interfaces/msg/Time"](sec=int(stamps[i] // 10**9), nanosec=int(stamps[i] % 10**9))
            message = types["geometry_msgs/msg/PointStamped"](
                header=types["std_msgs/msg/Header"](stamp=stamp, frame_id="world"),
                point=types["geometry_msgs/msg/Point"](*x[i]))
            writer.write(connection, int(received[i]), store.serialize_cdr(message, connection.msgtype))
    return path


def _move_rest_move():
    """Along x to (0.012, 0, 0) in 0.3 mm steps, 1 s at rest there, then along y in 0.3 mm steps (3-D, metres)."""
    there = np.column_stack([np.arange(41) * 0.3e-3, np.zeros(41), np.zeros(41)])
    rest = np.repeat(there[-1:], RATE, axis=0)
    away = there[-1] + np.column_stack([np.zeros(40), np.arange(1, 41) * 0.3e-3, np.zeros(40)])
    x = np.concatenate([there, rest, away])
    return x, len(there) + len(rest)  # the positions and the index of the first sample after the rest


def test_the_stretch_after_a_pause_starts_at_the_last_sample_within_pause_distance_of_the_rest(tmp_path):
    x, first_away = _move_rest_move()
    stamps = START_NS + np.arange(len(x)) * (10**9 // RATE)
    bag = _write(tmp_path / "bag", x, stamps, stamps + 1000)
    distance = 1e-3
    demos = load_rosbag(bag, "/tip", group_by="pause", pause_distance=distance, pause_duration=0.5)
    assert len(demos) == 2
    rest = x[first_away - 1]
    after = np.arange(first_away - 1, len(x))
    within = np.linalg.norm(x[after] - rest, axis=1) <= distance
    start = int(after[np.flatnonzero(~within)[0] - 1])  # the last sample before the path leaves the ball
    assert start == first_away + 2  # 0.9 mm from the rest; the next is 1.2 mm away
    np.testing.assert_array_equal(demos[1].x, x[start:])
    # the rule's other end: the first stretch ends at the first sample within pause_distance of the rest
    end = int(np.flatnonzero(np.linalg.norm(x[:first_away] - rest, axis=1) <= distance)[0])
    assert end == 37  # 0.9 mm before the rest; the one before is 1.2 mm away
    np.testing.assert_array_equal(demos[0].x, x[: end + 1])


def test_a_folder_where_only_some_bags_are_stamped_keeps_each_bags_own_clock(tmp_path):
    """Bag a has header stamps, bag b's are all zero: a keeps its stamps, b alone falls back to receive times."""
    x, _ = _move_rest_move()
    x = x[:41]
    rng = np.random.default_rng(0)
    stamps = START_NS + np.arange(41) * (10**9 // RATE) + rng.integers(-2_000_000, 2_000_001, 41)
    received = START_NS + np.arange(41) * (10**9 // RATE) + 7_000_000 + (np.arange(41) % 3) * 1_000_000
    folder = tmp_path / "bags"
    folder.mkdir()
    _write(folder / "a", x, stamps, received)
    _write(folder / "b", x, np.zeros(41, dtype=np.int64), received)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        demos = load_rosbag(folder, "/tip", group_by="bag")
    assert [demo.label for demo in demos] == ["a/0", "b/0"]
    np.testing.assert_allclose(demos[0].t, (stamps - stamps[0]) / 1e9, rtol=0, atol=1e-9)
    np.testing.assert_allclose(demos[1].t, (received - received[0]) / 1e9, rtol=0, atol=1e-9)
    messages = [str(warning.message) for warning in caught]
    assert any(str(folder / "b") in message for message in messages), messages
    assert not any(str(folder / "a") + "," in message or message.endswith(str(folder / "a")) for message in messages)
