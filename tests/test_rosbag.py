"""ROS bags through lfd: bags written by rosbags' own writers (ROS 1, ROS 2 sqlite3 and mcap), read back, no mocks.

The recording: a helix of radius 0.1 m rising 0.05 m over half a turn, played three times (there, back, there) with a
minimum-jerk timing of 2 s, at 100 Hz, with 1 s rests before, between and after; header stamps jitter by +-2 ms and
the bag's receive times trail them by 3 ms. Oracles: the generator's own samples and motion intervals, the helix's
closed-form length, and scipy's Rotation for the /tf chain.
"""

from __future__ import annotations

import csv
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from lfd.datasets import BagError, load_rosbag
from lfd.pipeline import LoadRosbag

RADIUS, RISE, TURN = 0.1, 0.05, np.pi
HELIX_LENGTH = TURN * np.hypot(RADIUS, RISE / TURN)  # closed form: theta * sqrt(r^2 + c^2) for z = c theta
RATE, MOVE, REST = 100, 2.0, 1.0
START_NS = 1_700_000_000 * 10**9
WORLD_BASE = (np.array([1.0, 0.0, 0.5]), Rotation.from_euler("z", 90, degrees=True))


def _recording(seed: int = 0):
    """Positions (n, 3), true times (n,) s, header stamps and receive times (n,) ns, and the motion intervals (s)."""
    rng = np.random.default_rng(seed)
    tau = np.linspace(0.0, 1.0, int(MOVE * RATE))
    phase = 10 * tau**3 - 15 * tau**4 + 6 * tau**5  # minimum jerk
    rest = int(REST * RATE)
    pieces, motions, clock = [], [], 0
    for direction in (1, -1, 1):
        angle = TURN * (phase if direction > 0 else 1 - phase)
        stretch = np.column_stack([RADIUS * np.cos(angle), RADIUS * np.sin(angle), RISE * angle / TURN])
        pieces += [np.repeat(stretch[:1], rest, 0), stretch]
        motions.append(((clock + rest) / RATE, (clock + rest + len(stretch) - 1) / RATE))
        clock += rest + len(stretch)
    pieces.append(np.repeat(pieces[-1][-1:], rest, 0))
    x = np.concatenate(pieces)
    true_ns = START_NS + np.arange(len(x)) * (10**9 // RATE)
    stamps = true_ns + rng.integers(-2_000_000, 2_000_001, len(x))
    return x, stamps, stamps + 3_000_000, motions


def _time(store, ns: int):
    return store.types["builtin_interfaces/msg/Time"](sec=int(ns // 10**9), nanosec=int(ns % 10**9))


def _header(store, ns: int, frame: str, seq: int):
    extra = {"seq": seq} if "seq" in store.fielddefs["std_msgs/msg/Header"][1][0] else {}
    return store.types["std_msgs/msg/Header"](**extra, stamp=_time(store, ns), frame_id=frame)


def _messages(store, x, stamps):
    """Per topic: (message type, [(index, message)]) for /ee_pose, /joint_states and /tf, /tf_static."""
    types = store.types
    vector, quat = types["geometry_msgs/msg/Vector3"], types["geometry_msgs/msg/Quaternion"]

    def transform(i, parent, child, translation, rotation):
        q = rotation.as_quat()
        return types["geometry_msgs/msg/TransformStamped"](
            header=_header(store, stamps[i], parent, i), child_frame_id=child,
            transform=types["geometry_msgs/msg/Transform"](translation=vector(*translation), rotation=quat(*q)))

    yaw = Rotation.from_euler("z", np.arctan2(x[:, 1], x[:, 0])[:, None])
    poses = [types["geometry_msgs/msg/PoseStamped"](
        header=_header(store, stamps[i], "world", i),
        pose=types["geometry_msgs/msg/Pose"](position=types["geometry_msgs/msg/Point"](*x[i]),
                                             orientation=quat(*yaw[i].as_quat()))) for i in range(len(x))]
    joints, order = [], [("j1", "j2", "j3"), ("j3", "j1", "j2")]
    for i in range(len(x)):  # names in varying order, and a gripper publishing on the same topic now and then
        names = order[i % 2]
        values = [10 * x[i, int(name[1]) - 1] for name in names]
        joints.append((i, types["sensor_msgs/msg/JointState"](
            header=_header(store, stamps[i], "", i), name=list(names), position=np.array(values),
            velocity=np.zeros(0), effort=np.zeros(0))))
        if i % 50 == 25:
            joints.append((i, types["sensor_msgs/msg/JointState"](
                header=_header(store, stamps[i], "", i), name=["gripper"], position=np.array([0.04]),
                velocity=np.zeros(0), effort=np.zeros(0))))
    tf_message = types["tf2_msgs/msg/TFMessage"]
    half = Rotation.from_euler("x", 30, degrees=True)  # base -> link -> tool: half of the offset on each link
    tf = [(i, tf_message(transforms=[
        transform(i, "base", "link", x[i] / 2, half),
        transform(i, "link", "tool", half.inv().apply(x[i] / 2), half.inv()),
        transform(i, "odom", "robot", x[i], Rotation.identity())])) for i in range(len(x))]
    static = [(0, tf_message(transforms=[transform(0, "world", "base", *WORLD_BASE)]))]
    return {
        "/ee_pose": ("geometry_msgs/msg/PoseStamped", list(enumerate(poses))),
        "/joint_states": ("sensor_msgs/msg/JointState", joints),
        "/tf": ("tf2_msgs/msg/TFMessage", tf),
        "/tf_static": ("tf2_msgs/msg/TFMessage", static),
    }


def write_bag(path: Path, topics: dict, received, ros: int = 2, storage: str = "sqlite3", qos=None) -> Path:
    """Write ``topics`` (topic -> (type, [(index, message)])) with rosbags' own writer; receive time by index."""
    store = _store(ros)
    if ros == 1:
        from rosbags.rosbag1 import Writer

        writer = Writer(path)
    else:
        from rosbags.rosbag2 import StoragePlugin, Writer

        plugin = StoragePlugin.MCAP if storage == "mcap" else StoragePlugin.SQLITE3
        writer = Writer(path, version=9, storage_plugin=plugin)
    rows = []
    with writer:
        for topic, (msgtype, messages) in topics.items():
            options = {"offered_qos_profiles": qos[topic]} if qos and topic in qos else {}
            connection = writer.add_connection(topic, msgtype, typestore=store, **options)
            rows += [(int(received[i]), n, connection, message) for n, (i, message) in enumerate(messages)]
        for when, _, connection, message in sorted(rows, key=lambda row: (row[0], row[1])):
            data = store.serialize_ros1(message, connection.msgtype) if ros == 1 else \
                store.serialize_cdr(message, connection.msgtype)
            writer.write(connection, when, data)
    return path


def _store(ros: int):
    """rosbags' Noetic or Humble type store; Noetic's lacks tf2_msgs, registered from its .msg definition."""
    from rosbags.typesys import Stores, get_types_from_msg, get_typestore

    if ros == 2:
        return get_typestore(Stores.ROS2_HUMBLE)
    store = get_typestore(Stores.ROS1_NOETIC)
    store.register(get_types_from_msg("geometry_msgs/TransformStamped[] transforms", "tf2_msgs/msg/TFMessage"))
    return store


def _best_effort():
    from rosbags.interfaces import Qos, QosDurability, QosHistory, QosLiveliness, QosReliability, QosTime

    never = QosTime(2147483647, 4294967295)
    return [Qos(QosHistory.KEEP_LAST, 10, QosReliability.BEST_EFFORT, QosDurability.TRANSIENT_LOCAL, never, never,
                QosLiveliness.AUTOMATIC, never, False)]


@pytest.fixture(scope="module")
def recording():
    return _recording()


@pytest.fixture(scope="module")
def bags(tmp_path_factory, recording):
    """The same recording as a ROS 1 bag, a ROS 2 sqlite3 bag (/ee_pose best effort, transient local), a ROS 2 mcap."""
    x, stamps, received, _ = recording
    folder = tmp_path_factory.mktemp("bags")
    return {
        "ros1": write_bag(folder / "demo_ros1.bag", _messages(_store(1), x, stamps), received, ros=1),
        "ros2": write_bag(folder / "demo_ros2", _messages(_store(2), x, stamps), received,
                          qos={"/ee_pose": _best_effort()}),
        "mcap": write_bag(folder / "demo_mcap", _messages(_store(2), x, stamps), received, storage="mcap"),
    }


def _check_split(demos, recording, expected_x, expected_q=None, pause_distance=1e-3, atol=0.0):
    """Three demos, each a contiguous run of the written samples covering one motion, starting and ending at rest."""
    x, stamps, _, motions = recording
    seconds = (stamps - stamps[0]) / 1e9
    assert len(demos) == 3
    for demo, source, (begin, end) in zip(demos, demos.meta["sources"], motions, strict=True):
        first = int(np.searchsorted(stamps, round(source["start"] * 1e9) - 1000))
        span = slice(first, first + demo.n_samples)
        np.testing.assert_allclose(demo.x, expected_x[span], rtol=0, atol=atol)
        if expected_q is not None:  # the same rotation (q and -q are one), sample for sample
            angle = (Rotation.from_quat(demo.q) * Rotation.from_quat(expected_q[span]).inv()).magnitude()
            assert angle.max() <= 1e-7
        np.testing.assert_allclose(demo.t, seconds[span] - seconds[first], atol=1e-9)
        assert seconds[first] <= begin + 0.3 and seconds[span][-1] >= end - 0.3  # the whole motion, give or take
        assert seconds[first] >= begin - REST and seconds[span][-1] <= end + REST  # not the neighbouring ones
        rest_start, rest_end = x[int(round(begin * RATE))], x[int(round(end * RATE))]
        assert np.linalg.norm(x[first] - rest_start) <= 2 * pause_distance
        assert np.linalg.norm(x[span][-1] - rest_end) <= 2 * pause_distance


@pytest.mark.parametrize("which", ["ros1", "ros2", "mcap"])
def test_pose_topic_splits_at_pauses(bags, recording, which):
    demos = load_rosbag(bags[which], "/ee_pose")
    yaw = Rotation.from_euler("z", np.arctan2(recording[0][:, 1], recording[0][:, 0])[:, None]).as_quat()
    _check_split(demos, recording, recording[0], yaw)
    assert demos.name == "ee_pose" and demos.meta["time_source"] == "header" and demos.meta["orientation"] == "q"
    assert demos.meta["sources"][0]["bag"] == str(bags[which]) and demos.meta["sources"][0]["topic"] == "/ee_pose"
    for demo in demos:  # each a full pass over the helix: its closed-form length, less the creeping starts
        assert HELIX_LENGTH - 4e-3 <= demo.path_length() <= HELIX_LENGTH + 1e-9


def test_ros1_and_ros2_give_the_same_demos(bags):
    """The ROS 2 bag's /ee_pose was offered best effort and transient local (not the default QoS): same demos."""
    from rosbags.highlevel import AnyReader
    from rosbags.interfaces import QosDurability, QosReliability

    with AnyReader([bags["ros2"]]) as reader:
        (qos,) = next(c for c in reader.connections if c.topic == "/ee_pose").ext.offered_qos_profiles
    assert (qos.reliability, qos.durability) == (QosReliability.BEST_EFFORT, QosDurability.TRANSIENT_LOCAL)
    one, two = (load_rosbag(bags[which], "/ee_pose", kind="pose") for which in ("ros1", "ros2"))
    by_file = load_rosbag(bags["ros2"] / "demo_ros2.db3", "/ee_pose", orientation=False)  # the file names its folder
    assert by_file.meta["orientation"] == "dropped" and not by_file[0].has_orientation
    for a, b, c in zip(one, two, by_file, strict=True):
        np.testing.assert_array_equal(c.x, b.x)
        np.testing.assert_array_equal(a.t, b.t)
        np.testing.assert_array_equal(a.x, b.x)
        np.testing.assert_array_equal(a.q, b.q)


def test_a_folder_of_bags_one_demo_per_bag(bags, recording, tmp_path):
    """A folder holding a ROS 1 bag and a ROS 2 bag folder: read in name order, each its own demonstration."""
    (tmp_path / "a.bag").symlink_to(bags["ros1"])
    (tmp_path / "b").symlink_to(bags["ros2"], target_is_directory=True)
    (tmp_path / "notes.txt").write_text("not a bag, not read")
    demos = load_rosbag(tmp_path, "/ee_pose", group_by="bag", orientation=False)
    assert [demo.label for demo in demos] == ["a/0", "b/0"]
    assert [source["bag"] for source in demos.meta["sources"]] == [str(tmp_path / "a.bag"), str(tmp_path / "b")]
    for demo in demos:
        np.testing.assert_array_equal(demo.x, recording[0])
    assert len(load_rosbag(tmp_path, "/ee_pose")) == 6  # then at the rests within each


def test_tf_chain_is_composed_through_the_static_transform(bags, recording):
    """world -> base (static, /tf_static) -> link -> tool (moving): the tool is at R_wb p + t_wb (scipy oracle)."""
    translation, rotation = WORLD_BASE
    demos = load_rosbag(bags["ros2"], "/tf", frame="world", child_frame="tool")
    turned = np.repeat(rotation.as_quat()[None], len(recording[0]), 0)  # link and tool rotations cancel
    _check_split(demos, recording, rotation.apply(recording[0]) + translation, turned, atol=1e-12)
    assert demos.name == "tool" and demos.meta["kind"] == "tf"
    # the inverse walk of the same tree (world in tool's frame), one demo per bag
    inverse = load_rosbag(bags["ros1"], "/tf", frame="/tool", child_frame="world", group_by="bag")
    expected = -rotation.apply(recording[0]) - translation  # tool -> world is a pure inverse; check its norm
    np.testing.assert_allclose(np.linalg.norm(inverse[0].x, axis=1), np.linalg.norm(expected, axis=1), atol=1e-9)


def test_joint_states_by_name_in_any_order(bags, recording):
    demos = load_rosbag(bags["ros1"], "/joint_states", joints=["j2", "j3"], pause_distance=1e-2)
    x, stamps, _, _ = recording
    assert demos.n_dims == 2 and demos.meta["joints"] == ["j2", "j3"] and demos.meta["skipped_messages"] > 0
    assert len(demos) == 3
    first = int(np.searchsorted(stamps, round(demos.meta["sources"][1]["start"] * 1e9) - 1000))
    np.testing.assert_allclose(demos[1].x, 10 * x[first:first + demos[1].n_samples, 1:3], rtol=0, atol=1e-12)


def test_time_ranges_and_receive_times(bags, recording):
    x, stamps, received, motions = recording
    ranges = [(begin - 0.1, end + 0.1) for begin, end in motions]
    demos = load_rosbag(bags["ros2"], "/tf", frame="odom", child_frame="robot", group_by=ranges, stamps="receive")
    assert len(demos) == 3 and demos.meta["time_source"] == "receive"
    seconds = (received - received[0]) / 1e9
    for demo, (begin, end) in zip(demos, ranges, strict=True):
        inside = (seconds >= begin) & (seconds <= end)
        np.testing.assert_array_equal(demo.x, x[inside])


def test_zero_stamps_fall_back_to_receive_times(tmp_path, recording):
    x, _, received, _ = recording
    store = _store(2)
    topics = _messages(store, x[:300], np.zeros(300, dtype=np.int64))
    bag = write_bag(tmp_path / "unstamped", {"/ee_pose": topics["/ee_pose"]}, received)
    with pytest.warns(UserWarning, match="receive times"):
        demos = load_rosbag(bag, "/ee_pose", group_by="bag")
    np.testing.assert_allclose(demos[0].t, (received[:300] - received[0]) / 1e9, atol=1e-9)
    assert demos.meta["time_source"] == "receive"


def test_odometry_and_transform_stamped_topics(tmp_path, recording):
    x, stamps, received, _ = recording
    store, n = _store(2), 300
    types = store.types
    turn = Rotation.from_euler("xyz", np.column_stack([np.zeros(n), np.linspace(0, 1, n), np.linspace(0, 2, n)]))
    q = turn.as_quat()
    point, quat = types["geometry_msgs/msg/Point"], types["geometry_msgs/msg/Quaternion"]
    pose = [types["geometry_msgs/msg/PoseWithCovariance"](
        pose=types["geometry_msgs/msg/Pose"](point(*x[i]), quat(*q[i])), covariance=np.zeros(36)) for i in range(n)]
    twist = types["geometry_msgs/msg/TwistWithCovariance"](
        twist=types["geometry_msgs/msg/Twist"](types["geometry_msgs/msg/Vector3"](0, 0, 0),
                                               types["geometry_msgs/msg/Vector3"](0, 0, 0)), covariance=np.zeros(36))
    odometry = [(i, types["nav_msgs/msg/Odometry"](header=_header(store, stamps[i], "odom", i), child_frame_id="base",
                                                   pose=pose[i], twist=twist)) for i in range(n)]
    transforms = [(i, types["geometry_msgs/msg/TransformStamped"](
        header=_header(store, stamps[i], "world", i), child_frame_id="tool",
        transform=types["geometry_msgs/msg/Transform"](types["geometry_msgs/msg/Vector3"](*x[i]), quat(*q[i]))))
        for i in range(n)]
    bag = write_bag(tmp_path / "odometry", {"/odom": ("nav_msgs/msg/Odometry", odometry),
                                            "/ee_tf": ("geometry_msgs/msg/TransformStamped", transforms)}, received)
    for topic, kind in (("/odom", "odometry"), ("/ee_tf", "transform")):
        demos = load_rosbag(bag, topic, group_by="bag")
        assert demos.meta["kind"] == kind and demos.meta["orientation"] == "q"
        np.testing.assert_array_equal(demos[0].x, x[:n])
        np.testing.assert_allclose(demos[0].q, q, rtol=0, atol=1e-15)
        np.testing.assert_allclose(demos[0].t, (stamps[:n] - stamps[0]) / 1e9, rtol=0, atol=1e-12)


# -------------------------------------------------------------------------------------------------- bad input


def test_missing_and_non_bags(tmp_path):
    with pytest.raises(FileNotFoundError, match="nowhere.bag does not exist"):
        load_rosbag(tmp_path / "nowhere.bag", "/ee_pose")
    fake = tmp_path / "fake.bag"
    fake.write_text("not a bag")
    with pytest.raises(BagError, match=r"fake.bag cannot be read as a ROS bag"):
        load_rosbag(fake, "/ee_pose")
    (tmp_path / "notes.txt").write_text("hello")
    with pytest.raises(BagError, match="notes.txt is not a ROS bag"):
        load_rosbag([tmp_path / "notes.txt"], "/ee_pose")
    empty = tmp_path / "empty"
    empty.mkdir()
    with pytest.raises(BagError, match="empty holds no ROS bag"):
        load_rosbag(empty, "/ee_pose")


def test_topic_and_type_errors_name_bag_topic_and_problem(bags):
    bag = bags["ros2"]
    with pytest.raises(BagError, match=r"no topic '/pose'"):  # the Hydra stage checks when it is built
        LoadRosbag(str(bag), "/pose")
    with pytest.raises(ValueError, match="name the bag, dataset.path="):
        LoadRosbag()()
    with pytest.raises(BagError, match=r"no topic '/pose'; the bag's topics: /ee_pose \(geometry_msgs/msg/PoseStamped"):
        load_rosbag(bag, "/pose")
    with pytest.raises(BagError, match=r"'/joint_states': messages are sensor_msgs/msg/JointState, but kind='pose'"):
        load_rosbag(bag, "/joint_states", kind="pose")
    with pytest.raises(BagError, match=r"name the topic to read \(3 readable topics\)"):
        load_rosbag(bag)
    with pytest.raises(BagError, match=r"topic '/tf'.*no chain of transforms from 'world' to 'robot'.*odom -> robot"):
        load_rosbag(bag, "/tf", frame="world", child_frame="robot")
    with pytest.raises(BagError, match=r"topic '/tf'.*name frame"):
        load_rosbag(bag, "/tf")
    with pytest.raises(BagError, match=r"topic '/joint_states'.*joint\(s\) \['wrist'\]; the joints in the bag: "
                                       r"\['j1', 'j2', 'j3', 'gripper'\]"):
        load_rosbag(bag, "/joint_states", joints=["j1", "wrist"])


def test_unreadable_type_backwards_stamps_and_other_type(tmp_path, recording):
    x, stamps, received, _ = recording
    store = _store(2)
    types = store.types
    points = [(i, types["geometry_msgs/msg/PointStamped"](header=_header(store, stamps[i], "world", i),
                                                         point=types["geometry_msgs/msg/Point"](*x[i])))
              for i in range(300)]
    text = [(0, types["std_msgs/msg/String"](data="hello"))]
    bag = write_bag(tmp_path / "points", {"/ee_pose": ("geometry_msgs/msg/PointStamped", points),
                                          "/note": ("std_msgs/msg/String", text)}, received)
    with pytest.raises(BagError, match=rf"rosbag {bag}, topic '/note': message type std_msgs/msg/String, which lfd "
                                       "does not read"):
        load_rosbag(bag, "/note")
    with pytest.raises(BagError, match="messages are geometry_msgs/msg/PointStamped, but kind='pose'"):
        load_rosbag(bag, "/ee_pose", kind="pose")
    demos = load_rosbag(bag, group_by="bag")  # the one readable topic, of the kind its type says
    assert demos.meta["kind"] == "point" and demos.meta["orientation"] == "none"
    np.testing.assert_array_equal(demos[0].x, x[:300])

    shuffled = stamps[:300].copy()
    shuffled[150] = shuffled[148]  # a stamp that goes back 20 ms within the one demonstration
    backwards = [(i, types["geometry_msgs/msg/PointStamped"](header=_header(store, shuffled[i], "world", i),
                                                            point=types["geometry_msgs/msg/Point"](*x[i])))
                 for i in range(300)]
    bag = write_bag(tmp_path / "backwards", {"/ee_pose": ("geometry_msgs/msg/PointStamped", backwards)}, received)
    with pytest.raises(BagError, match=rf"rosbag {bag}, topic '/ee_pose': header stamps go backwards at message 150"):
        load_rosbag(bag, "/ee_pose")


# ------------------------------------------------------------------------------------------- to LeRobot, to a run


def test_lfd_export_rosbag_gives_a_lerobot_dataset(bags, tmp_path):
    """One command: bag -> pauses split -> SS at 5 mm -> 0.1 m/s at 100 Hz -> LeRobot; LeRobotDataset opens it."""
    from lerobot.datasets.lerobot_dataset import LeRobotDataset

    from lfd.lerobot.command import export_main

    target = tmp_path / "from_bag"
    export_main(["rosbag", str(bags["ros1"]), str(target), "--topic", "/ee_pose", "--ss", "0.005",
                 "--timing", "constant", "--speed", "0.1", "--fps", "100"])
    dataset = LeRobotDataset("lfd/from_bag", root=target, video_backend="pyav")
    assert dataset.meta.total_episodes == 3 and dataset.fps == 100
    table = dataset.hf_dataset.with_format("numpy")[:]
    episodes = np.asarray(table["episode_index"])
    for episode in range(3):
        rows = episodes == episode
        s = np.asarray(table["observation.arc_length"])[rows].ravel()
        # constant feed rate, closed form: L / ceil(L fps / speed) per frame, just under speed / fps = 1 mm
        assert len(s) - 1 == int(np.ceil(s[-1] * 100 / 0.1 - 1e-6))
        np.testing.assert_allclose(np.diff(s), s[-1] / (len(s) - 1), rtol=0, atol=1e-6)
        assert HELIX_LENGTH - 0.01 <= s[-1] <= HELIX_LENGTH
        chords = np.linalg.norm(np.diff(np.asarray(table["observation.state"])[rows], axis=0), axis=1)
        assert chords.max() <= 0.1 / 100 + 1e-6
        np.testing.assert_allclose(np.asarray(table["timestamp"])[rows], np.arange(rows.sum()) / 100, atol=1e-5)


def test_lfd_run_on_a_bag_reports(bags, tmp_path):
    """``lfd dataset=rosbag dataset.path=... resample=ss align=gmr`` runs, then ``lfd-report`` reads the run."""
    run = tmp_path / "run"
    env = {**os.environ, "PYTHONPATH": str(Path(__file__).resolve().parents[1]), "HF_HUB_OFFLINE": "1",
           "MPLBACKEND": "Agg"}
    command = [sys.executable, "-c", "from lfd.cli import main; main()", "dataset=rosbag",
               f"dataset.path={bags['ros2']}", "dataset.topic=/ee_pose", "resample=ss", "resample.delta=0.005",
               "align=gmr", f"hydra.run.dir={run}", "runner.progress=false"]
    result = subprocess.run(command, env=env, capture_output=True, text=True, timeout=300)
    assert result.returncode == 0, result.stderr[-3000:]
    assert "1 group(s), 0 failed" in result.stdout
    from lfd.cli import report_main

    rows = list(csv.DictReader((run / "metrics.csv").open()))
    assert [(row["group"], row["n_demos"], row["error"]) for row in rows] == [("ee_pose", "3", "")]
    with pytest.raises(SystemExit) as exited:
        report_main([str(run)])
    assert exited.value.code == 0
    assert "| SS/GMR | 1 |" in (run / "report.md").read_text()
