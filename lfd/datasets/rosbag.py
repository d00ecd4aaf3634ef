"""Demonstrations from ROS bags: ROS 1 ``.bag`` files and ROS 2 bag folders (``.db3`` or ``.mcap``), read with the
pure-Python ``rosbags`` package (no ROS install).

What a topic gives, by its message type (``kind``):

==============  ===================================  ===================================================
kind            message type                         positions ``x`` (orientation ``q``, x y z w)
==============  ===================================  ===================================================
``pose``        ``geometry_msgs/PoseStamped``        ``pose.position`` (3,), ``pose.orientation``
``odometry``    ``nav_msgs/Odometry``                ``pose.pose.position`` (3,), ``pose.pose.orientation``
``point``       ``geometry_msgs/PointStamped``       ``point`` (3,)
``transform``   ``geometry_msgs/TransformStamped``   ``transform.translation`` (3,), ``transform.rotation``
``tf``          ``tf2_msgs/TFMessage`` (``/tf``)     the origin of ``child_frame`` in ``frame``, composed
                                                     along the transform tree (``/tf_static`` included)
``joints``      ``sensor_msgs/JointState``           ``position`` of the named joints (n_joints,)
==============  ===================================  ===================================================

Times are the messages' header stamps, in seconds from the first sample of each demonstration. Each bag decides on
its own: a bag whose topic has any zero header stamp (never filled, or not yet filled by a publisher starting up)
falls back to the bag's receive times, with a warning that names that bag and topic (for /tf: the edges of the chain
with zero stamps, and then every edge of the chain uses receive times, so that they share one clock). Each
``meta["sources"]`` entry says which clock its demo has, and ``meta["time_source"]`` is ``"header"``, ``"receive"``,
or ``"mixed"`` for a folder of bags that differ.

Demonstrations are split by bag file (one bag, or a folder of bags), then within each bag by a list of
``(start, end)`` times or by pauses. A pause is found on the arc length, as spatial sampling sees it: the path is
sampled every ``pause_distance``, and where its points stay within ``2 pause_distance`` for longer than
``pause_duration`` seconds (default: a second; a shorter hesitation stays inside its demonstration), that is a
stationary interval. Gaussian sensor noise would add arc length at rest (single points around the rest); the
positions the detector sees are averaged over as many samples as bring a robust estimate of the noise well below
``pause_distance`` (none for clean data), and the rest's few noisy points stay within the ``2 pause_distance`` ball,
so that noise neither cuts a pause into two nor becomes a demonstration of its own.

Every check runs before any demonstration is built, and each error names the bag, the topic and the problem.
"""

from __future__ import annotations

import math
import operator
import os
import warnings
from collections import defaultdict, deque
from collections.abc import Sequence
from contextlib import ExitStack
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from lfd.demos import Demo, DemoError, DemoSet

__all__ = ["MESSAGE_TYPES", "BagError", "check_rosbag", "load_rosbag"]

#: The message types lfd reads, per kind (ROS 2 spelling; ROS 1 bags are read with the same names).
MESSAGE_TYPES = {
    "pose": ("geometry_msgs/msg/PoseStamped",),
    "odometry": ("nav_msgs/msg/Odometry",),
    "point": ("geometry_msgs/msg/PointStamped",),
    "transform": ("geometry_msgs/msg/TransformStamped",),
    "tf": ("tf2_msgs/msg/TFMessage", "tf/msg/tfMessage"),
    "joints": ("sensor_msgs/msg/JointState",),
}
_KIND_OF = {msgtype: kind for kind, msgtypes in MESSAGE_TYPES.items() for msgtype in msgtypes}
_STATIC_TF = "/tf_static"


class BagError(DemoError):
    """A bag, or a topic in it, cannot give demonstrations; the message names the bag, the topic and why."""


# ----------------------------------------------------------------------------------------------------------- bags


def _bag_paths(path: str | os.PathLike | Sequence[str | os.PathLike]) -> list[Path]:
    """The bags that ``path`` names: a ``.bag`` file, a ROS 2 bag folder, or a folder (or list) of them."""
    if isinstance(path, str | os.PathLike):
        path = Path(path)
        if not path.exists():
            raise FileNotFoundError(f"rosbag: {path} does not exist")
        if path.is_file() and path.suffix in (".db3", ".mcap") and (path.parent / "metadata.yaml").is_file():
            return [path.parent]
        if path.is_dir() and not (path / "metadata.yaml").is_file():
            bags = sorted(p for p in path.iterdir() if (p.suffix == ".bag" and p.is_file())
                          or (p / "metadata.yaml").is_file())
            if not bags:
                raise BagError(f"rosbag: folder {path} holds no ROS bag (.bag files, or ROS 2 bag folders with a "
                               "metadata.yaml)")
            return bags
        paths = [path]
    else:
        paths = [Path(p) for p in path]
        if not paths:
            raise BagError("rosbag: no bag given")
    for bag in paths:
        if not bag.exists():
            raise FileNotFoundError(f"rosbag: {bag} does not exist")
        if not ((bag.is_file() and bag.suffix == ".bag") or (bag / "metadata.yaml").is_file()):
            raise BagError(f"rosbag: {bag} is not a ROS bag (a ROS 1 .bag file, or a ROS 2 bag folder with a "
                           "metadata.yaml)")
    return paths


def _open(bag: Path, stack: ExitStack):
    """An open ``AnyReader`` on one bag; a file that is not a readable bag raises :class:`BagError`."""
    from rosbags.highlevel import AnyReader
    from rosbags.typesys import Stores, get_typestore

    try:
        return stack.enter_context(AnyReader([bag], default_typestore=get_typestore(Stores.LATEST)))
    except Exception as error:  # noqa: BLE001 - rosbags raises its own error types, and sqlite/yaml ones beneath
        raise BagError(f"rosbag: {bag} cannot be read as a ROS bag: {error}") from None


def _topic_kind(reader, bag: Path, topic: str | None, kind: str | None) -> tuple[str, str]:
    """The topic to read and its kind, checked against the bag's topics and the asked kind."""
    topics = reader.topics
    listing = ", ".join(f"{name} ({info.msgtype}, {info.msgcount} message{'s' * (info.msgcount != 1)})"
                        for name, info in sorted(topics.items()))
    if topic is None:
        readable = [name for name, info in topics.items() if info.msgtype in _KIND_OF and name != _STATIC_TF]
        if kind is not None:
            readable = [name for name in readable if _KIND_OF[topics[name].msgtype] == kind]
        if len(readable) != 1:
            raise BagError(f"rosbag {bag}: name the topic to read ({len(readable)} readable topics); the bag's "
                           f"topics: {listing or 'none'}")
        topic = readable[0]
    if topic not in topics:
        raise BagError(f"rosbag {bag}: no topic '{topic}'; the bag's topics: {listing or 'none'}")
    msgtype = topics[topic].msgtype
    if msgtype not in _KIND_OF:
        known = ", ".join(f"{name} ({'/'.join(types)})" for name, types in MESSAGE_TYPES.items())
        raise BagError(f"rosbag {bag}, topic '{topic}': message type {msgtype}, which lfd does not read; lfd reads "
                       f"{known}")
    found = _KIND_OF[msgtype]
    if topics[topic].msgcount == 0:
        raise BagError(f"rosbag {bag}, topic '{topic}': no messages")
    if kind is not None and kind != found:
        raise BagError(f"rosbag {bag}, topic '{topic}': messages are {msgtype}, but kind='{kind}' reads "
                       f"{' or '.join(MESSAGE_TYPES[kind])}; use kind='{found}' or leave kind out")
    return topic, found


# ------------------------------------------------------------------------------------------------------- messages


@dataclass
class _Samples:
    """One topic of one bag as arrays: stamps (ns), receive times (ns), positions, orientations."""

    stamps: np.ndarray  # (n,) int64
    received: np.ndarray  # (n,) int64
    x: np.ndarray  # (n, d)
    q: np.ndarray | None  # (n, 4) or None
    clock: np.ndarray | None = None  # (n,) int64 ns: the times chosen (header stamps or receive times)
    source: str | None = None  # "header" or "receive"


def _choose_clock(samples: _Samples, stamps: str, where: str) -> _Samples:
    """The samples with their clock: header stamps, or the receive times when asked or when any stamp is zero."""
    if stamps == "receive":
        samples.clock, samples.source = samples.received, "receive"
        return samples
    zero = np.flatnonzero(samples.stamps == 0)
    if not zero.size:
        samples.clock, samples.source = samples.stamps, "header"
        return samples
    what = "are all zero" if zero.size == len(samples.stamps) else \
        f"are zero for {zero.size} of {len(samples.stamps)} messages (first at message {int(zero[0])})"
    warnings.warn(f"{where}: header stamps {what}; this bag uses the bag's receive times (stamps='receive' for "
                  "every bag)", stacklevel=3)
    samples.clock, samples.source = samples.received, "receive"
    return samples


def _messages(reader, topics: Sequence[str]):
    """(topic, receive time ns, message) for every message on ``topics``, in bag order."""
    connections = [connection for connection in reader.connections if connection.topic in topics]
    for connection, received, raw in reader.messages(connections=connections):
        yield connection.topic, received, reader.deserialize(raw, connection.msgtype)


_POSE_FIELDS = {
    "pose": ("pose.position", "pose.orientation"),
    "odometry": ("pose.pose.position", "pose.pose.orientation"),
    "transform": ("transform.translation", "transform.rotation"),
}


def _read_poses(reader, topic: str, kind: str) -> _Samples:
    """Stamps, positions (n, 3) and orientations (n, 4) of a pose-like topic, in one pass."""
    deserialize, rows, received = reader.deserialize, [], []
    connections = [connection for connection in reader.connections if connection.topic == topic]
    if kind == "point":
        for connection, when, raw in reader.messages(connections=connections):
            message = deserialize(raw, connection.msgtype)
            stamp, p = message.header.stamp, message.point
            rows.append((stamp.sec, stamp.nanosec, p.x, p.y, p.z))
            received.append(when)
    else:
        fields = operator.attrgetter(*_POSE_FIELDS[kind])
        for connection, when, raw in reader.messages(connections=connections):
            message = deserialize(raw, connection.msgtype)
            stamp, (p, o) = message.header.stamp, fields(message)
            rows.append((stamp.sec, stamp.nanosec, p.x, p.y, p.z, o.x, o.y, o.z, o.w))
            received.append(when)
    table = np.array(rows, dtype=np.float64)
    stamps = table[:, 0].astype(np.int64) * 1_000_000_000 + table[:, 1].astype(np.int64)
    return _Samples(stamps, np.array(received, dtype=np.int64), table[:, 2:5],
                    table[:, 5:9] if table.shape[1] == 9 else None)


def _read_joints(reader, bag: Path, topic: str, joints: Sequence[str] | None) -> tuple[_Samples, list[str], int]:
    """Stamps and the named joints' positions (n, n_joints); messages lacking one of the joints are skipped."""
    rows, stamps, received, seen, skipped = [], [], [], {}, 0
    columns: dict[tuple[str, ...], np.ndarray | None] = {}
    for _, when, message in _messages(reader, [topic]):
        names = tuple(message.name)
        if names not in columns:
            seen.update(dict.fromkeys(names))
            if joints is None and not rows:
                joints = list(names)
            index = {name: i for i, name in enumerate(names)}
            columns[names] = np.array([index[j] for j in joints]) if all(j in index for j in joints) else None
        chosen = columns[names]
        position = np.asarray(message.position, dtype=np.float64)
        if chosen is None or position.shape[0] != len(names):
            skipped += 1
            continue
        rows.append(position[chosen])
        stamps.append(message.header.stamp.sec * 1_000_000_000 + message.header.stamp.nanosec)
        received.append(when)
    if not rows:
        missing = [j for j in (joints or []) if j not in seen]
        raise BagError(f"rosbag {bag}, topic '{topic}': no JointState message has positions for joint(s) "
                       f"{missing or list(joints or [])}; the joints in the bag: {list(seen) or 'none'}")
    return (_Samples(np.array(stamps, dtype=np.int64), np.array(received, dtype=np.int64), np.array(rows), None),
            list(joints), skipped)


def _chain(edges: dict, frame: str, child_frame: str) -> list[tuple[str, str, bool]] | None:
    """The edges from ``frame`` to ``child_frame`` as (parent, child, forward), by breadth-first search."""
    neighbours = defaultdict(list)
    for parent, child in edges:
        neighbours[parent].append((child, (parent, child, True)))
        neighbours[child].append((parent, (parent, child, False)))
    previous, queue = {frame: None}, deque([frame])
    while queue:
        here = queue.popleft()
        if here == child_frame:
            path = []
            while previous[here] is not None:
                here, edge = previous[here]
                path.append(edge)
            return path[::-1]
        for there, edge in neighbours[here]:
            if there not in previous:
                previous[there] = (here, edge)
                queue.append(there)
    return None


def _edge(rows: list) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """One /tf edge's stamps (n,) ns, receive times (n,) ns and translation + rotation (n, 7)."""
    return (np.array([row[0] for row in rows], dtype=np.int64), np.array([row[1] for row in rows], dtype=np.int64),
            np.array([row[2] for row in rows], dtype=np.float64))


def _read_tf(reader, bag: Path, topic: str, frame: str, child_frame: str, stamps_mode: str = "header") -> _Samples:
    """The pose of ``child_frame`` in ``frame`` (n, 3) and (n, 4), composed along the /tf (and /tf_static) tree.

    The clock is the moving edge of the chain with the most messages; the other moving edges are interpolated at its
    times (translations linearly, rotations by slerp, held at their ends); static edges are constant. Every edge is
    on one clock: the header stamps, or the receive times when asked or when a moving edge has a zero stamp (with a
    warning naming those edges).
    """
    from scipy.spatial.transform import Rotation, Slerp

    topics = [topic] + ([_STATIC_TF] if _STATIC_TF in reader.topics and topic != _STATIC_TF else [])
    edges: dict[tuple[str, str], list] = defaultdict(list)
    static: set[tuple[str, str]] = set()
    for name, when, message in _messages(reader, topics):
        for transform in message.transforms:
            key = (transform.header.frame_id.lstrip("/"), transform.child_frame_id.lstrip("/"))
            if name == _STATIC_TF:
                static.add(key)
            stamp, translation, rotation = transform.header.stamp, transform.transform.translation, \
                transform.transform.rotation
            edges[key].append((stamp.sec * 1_000_000_000 + stamp.nanosec, when, (translation.x, translation.y,
                               translation.z, rotation.x, rotation.y, rotation.z, rotation.w)))
    frame, child_frame = frame.lstrip("/"), child_frame.lstrip("/")
    chain = _chain(edges, frame, child_frame)
    if chain is None or not chain:
        known = "; ".join(f"{parent} -> {child}" for parent, child in sorted(edges)) or "none"
        problem = "frame and child_frame are the same" if frame == child_frame else \
            f"no chain of transforms from '{frame}' to '{child_frame}'"
        raise BagError(f"rosbag {bag}, topic '{topic}': {problem}; the transforms in the bag: {known}")
    moving = [(parent, child) for parent, child, _ in chain if (parent, child) not in static]
    if not moving:
        raise BagError(f"rosbag {bag}, topic '{topic}': every transform from '{frame}' to '{child_frame}' is static; "
                       "a demonstration needs a moving frame")
    clock_key = max(moving, key=lambda key: len(edges[key]))
    arrays = {(parent, child): _edge(edges[(parent, child)]) for parent, child, _ in chain}  # each edge once
    zero = [f"{parent} -> {child}" for parent, child in moving if (arrays[(parent, child)][0] == 0).any()]
    source = "receive" if stamps_mode == "receive" or zero else "header"
    if zero and stamps_mode == "header":
        warnings.warn(f"rosbag {bag}, topic '{topic}': header stamps are zero on edge(s) {', '.join(zero)} of the "
                      f"chain {frame} -> {child_frame}; every edge of this bag's chain uses the bag's receive times",
                      stacklevel=3)
    column = 1 if source == "receive" else 0
    header, received, _ = arrays[clock_key]
    stamps = arrays[clock_key][column]
    at = (stamps - stamps[0]) / 1e9  # seconds, exact before the float conversion
    rotation, translation = Rotation.identity(len(stamps)), np.zeros((len(stamps), 3))
    for parent, child, forward in chain:
        times, values = arrays[(parent, child)][column], arrays[(parent, child)][2]
        if (parent, child) == clock_key:
            step_t, step_r = values[:, :3], Rotation.from_quat(values[:, 3:])
        elif (parent, child) in static:
            step_t, step_r = np.repeat(values[-1:, :3], len(at), 0), Rotation.from_quat(np.repeat(values[-1:, 3:],
                                                                                                  len(at), 0))
        else:  # another moving edge, at the clock's stamps
            order = np.argsort(times, kind="stable")
            times, values = times[order], values[order]
            keep = np.concatenate([[True], np.diff(times) > 0])
            times, values = (times[keep] - stamps[0]) / 1e9, values[keep]
            when = np.clip(at, times[0], times[-1])
            step_t = np.column_stack([np.interp(when, times, values[:, k]) for k in range(3)])
            step_r = Slerp(times, Rotation.from_quat(values[:, 3:]))(when) if len(times) > 1 else \
                Rotation.from_quat(np.repeat(values[:1, 3:], len(at), 0))
        if not forward:  # the edge parent -> child walked from child to parent: its inverse
            step_r = step_r.inv()
            step_t = -step_r.apply(step_t)
        translation = translation + rotation.apply(step_t)
        rotation = rotation * step_r
    return _Samples(header, received, translation, rotation.as_quat(), clock=stamps, source=source)


# ------------------------------------------------------------------------------------------------------ splitting


def _noise_std(x: np.ndarray) -> float:
    """A robust estimate of white sensor noise, per axis (the largest axis), in the unit of ``x``.

    From second differences: at rest they are ``n[i+1] - 2 n[i] + n[i-1]``, of std ``sqrt(6) sigma``, whose median
    absolute value is ``0.6745 sqrt(6) sigma``; a smooth motion adds only ``a dt^2`` to them, and the median ignores
    the few samples where it turns sharply.
    """
    if len(x) < 3:
        return 0.0
    second = np.abs(np.diff(x, 2, axis=0))
    return float(np.median(second, axis=0).max()) / (0.6744897501960817 * np.sqrt(6.0))


def _pauses(bounds: np.ndarray, where: np.ndarray, duration: float, radius: float, reach: int = 8) -> list:
    """The pauses among spatial samples: (k, m) where the points k..m stay within ``radius`` of point k from
    ``bounds[k]`` to ``bounds[m]``, for longer than ``duration``; overlapping ones merged.

    Points in motion are ``distance`` apart, so a run within ``2 distance`` holds a few of them; each point's run is
    looked at over its next ``reach`` points (vectorized), and a longer rest, seen as overlapping runs, is merged
    back into one.
    """
    count = len(bounds)
    last = np.arange(count)  # the last point of each point's run
    inside = np.ones(count, dtype=bool)
    for offset in range(1, min(reach, count - 1) + 1):
        near = np.zeros(count, dtype=bool)
        near[:-offset] = np.linalg.norm(where[offset:] - where[:-offset], axis=1) <= radius
        inside &= near
        last[inside] = np.arange(count)[inside] + offset
    starts = np.flatnonzero((last > np.arange(count)) & (bounds[last] - bounds > duration))
    pauses: list[tuple[int, int]] = []
    for k in starts:
        m = int(last[k])
        if pauses and k <= pauses[-1][1]:  # overlaps the one before: one rest
            pauses[-1] = (pauses[-1][0], max(pauses[-1][1], m))
        else:
            pauses.append((int(k), m))
    return pauses


def _pause_segments(t: np.ndarray, x: np.ndarray, duration: float, distance: float, label: str) -> list[slice]:
    """The moving stretches of a recording between stationary intervals longer than ``duration`` seconds.

    The path is spatially sampled every ``distance``; where its points stay within ``2 distance`` of one of them for
    longer than ``duration`` (a single step that long, or several around a rest), that is a pause. A stretch ends at
    the first sample within ``distance`` of the rest (the median position during the pause) and starts at the last
    such sample of the rest before it; stretches shorter than two steps are dropped.

    Sensor noise would make single spatial samples at rest (a noisy sample ``distance`` away from the last one),
    which cut a pause into steps shorter than ``duration`` or become stretches of their own. So the positions that
    SS sees are first averaged over ``n`` samples, ``n`` the least that brings the noise (:func:`_noise_std`,
    ``sigma``) six standard deviations of a difference below ``distance``: ``n >= 72 sigma^2 / distance^2`` (at
    most a quarter of ``duration``, with a warning beyond). Noise-free recordings (``n = 1``) are not changed; the
    stretches are cut from the recorded samples either way.
    """
    from scipy.ndimage import uniform_filter1d

    from lfd.sampling import spatial_sampling

    if np.linalg.norm(np.diff(x, axis=0), axis=1).sum() < distance:
        return []
    sigma = _noise_std(x)
    width = max(1, math.ceil(72.0 * sigma**2 / distance**2))
    widest = max(1, int(0.25 * duration / max(float(np.median(np.diff(t))), 1e-12)))
    if width > widest:
        warnings.warn(f"{label}: sensor noise of about {sigma:.3g} per axis is too large for pause_distance="
                      f"{distance:g} (average of {widest} samples at most within pause_duration / 4); pauses may be "
                      f"missed or found inside a motion: raise pause_distance to {6 * sigma * np.sqrt(2 / widest):.3g} "
                      "or more", stacklevel=3)
        width = widest
    seen = uniform_filter1d(x, width, axis=0, mode="nearest") if width > 1 else x
    sampled = spatial_sampling(t, seen, distance, label=label)
    bounds = np.concatenate([sampled.t, [t[-1]]])
    where = np.vstack([sampled.x, seen[-1:]])
    pauses = _pauses(bounds, where, duration, 2.0 * distance)
    segments, start_sample, start_step = [], 0, 0
    for pause in [*pauses, None]:
        if pause is None:
            end_step, stop, go = len(sampled.t) - 1, len(t) - 1, None
        else:  # the motion stops at the first sample within distance of the rest, resumes after the last one
            end_step = pause[0]
            inside = np.arange(np.searchsorted(t, bounds[pause[0]], side="left"),
                               np.searchsorted(t, bounds[pause[1]], side="right"))
            rest = np.median(seen[inside], axis=0)
            near = inside[np.linalg.norm(seen[inside] - rest, axis=1) <= distance]
            stop, go = (int(near[0]), int(near[-1])) if near.size else (int(inside[0]), int(inside[-1]))
        if end_step - start_step >= 2:
            segments.append(slice(start_sample, stop + 1))
        if pause is not None:
            start_sample, start_step = go, pause[1]
    return segments


def _time_segments(t: np.ndarray, ranges: Sequence[Sequence[float]], where: str) -> list[slice]:
    """The samples within each ``(start, end)`` range, seconds from the topic's first stamp in the bag."""
    segments = []
    for index, window in enumerate(ranges):
        start, end = (float(value) for value in window)
        if not end > start:
            raise BagError(f"{where}: time range {index} ({start:g}, {end:g}) is empty; give (start, end) with "
                           "end > start, in seconds from the topic's first stamp")
        first, last = np.searchsorted(t, start, side="left"), np.searchsorted(t, end, side="right")
        if last - first < 2:
            raise BagError(f"{where}: time range {index} ({start:g}, {end:g}) s holds {last - first} message(s); "
                           f"the topic spans 0 to {t[-1]:g} s")
        segments.append(slice(int(first), int(last)))
    return segments


# ------------------------------------------------------------------------------------------------------------ API


def _check(readers, bags: list[Path], topic: str | None, kind: str | None, frame: str | None,
           child_frame: str | None, joints: Sequence[str] | None) -> tuple[str, str]:
    """The topic and kind that every bag gives, and the options that kind needs; from the bags' indexes only."""
    checked = [_topic_kind(reader, bag, topic, kind) for reader, bag in zip(readers, bags, strict=True)]
    topic, kind = checked[0]
    for bag, (other_topic, other_kind) in zip(bags, checked, strict=True):
        if (other_topic, other_kind) != (topic, kind):
            raise BagError(f"rosbag {bag}: topic '{other_topic}' ({other_kind}) but {bags[0]} gives '{topic}' "
                           f"({kind}); one set needs one topic of one kind")
    if kind == "tf" and not (frame and child_frame):
        raise BagError(f"rosbag {bags[0]}, topic '{topic}': /tf holds many frames; name frame (the parent, e.g. "
                       "'world') and child_frame (e.g. 'tool0')")
    if kind != "tf" and (frame or child_frame):
        raise ValueError(f"load_rosbag: frame and child_frame apply to /tf topics, not to kind '{kind}'")
    if kind != "joints" and joints is not None:
        raise ValueError(f"load_rosbag: joints apply to JointState topics, not to kind '{kind}'")
    return topic, kind


def check_rosbag(
    path: str | os.PathLike | Sequence[str | os.PathLike],
    topic: str | None = None,
    *,
    kind: str | None = None,
    frame: str | None = None,
    child_frame: str | None = None,
    joints: Sequence[str] | None = None,
) -> tuple[str, str]:
    """Check bags and a topic as :func:`load_rosbag` does, from the bags' indexes (no message is read).

    Returns
    -------
    tuple of str
        The topic and its kind.
    """
    bags = _bag_paths(path)
    with ExitStack() as stack:
        readers = [_open(bag, stack) for bag in bags]
        return _check(readers, bags, topic, kind, frame, child_frame, joints)


def load_rosbag(
    path: str | os.PathLike | Sequence[str | os.PathLike],
    topic: str | None = None,
    *,
    kind: str | None = None,
    frame: str | None = None,
    child_frame: str | None = None,
    joints: Sequence[str] | None = None,
    group_by: str | Sequence[Sequence[float]] = "pause",
    pause_duration: float = 1.0,
    pause_distance: float = 1e-3,
    stamps: str = "header",
    orientation: bool = True,
    name: str | None = None,
) -> DemoSet:
    """Read the demonstrations recorded on one topic of one or several ROS bags.

    Parameters
    ----------
    path : path or sequence of paths
        A ROS 1 ``.bag`` file, a ROS 2 bag folder (with ``metadata.yaml``; its ``.db3`` or ``.mcap`` file also
        works), or a folder (or list) of bags, read in name order.
    topic : str, optional
        The topic, e.g. ``"/ee_pose"`` or ``"/tf"``; default: the bag's one topic that lfd reads.
    kind : {"pose", "odometry", "point", "transform", "tf", "joints"}, optional
        What to read; default: from the topic's message type. A topic of another type is an error.
    frame, child_frame : str
        For ``kind="tf"``: the parent frame (e.g. ``"world"``) and the frame whose origin is recorded (e.g.
        ``"tool0"``).
    joints : sequence of str, optional
        For ``kind="joints"``: the joint names, in the order of the state; default: every joint of the first
        message. Messages without all of them (another publisher on the topic) are skipped.
    group_by : "pause", "bag" or sequence of (start, end)
        How demonstrations are split within each bag: at pauses (a bag without pauses is one demonstration), not at
        all (one per bag), or by time ranges in seconds from the topic's first stamp in each bag.
    pause_duration : float
        Seconds: a stationary interval longer than this splits two demonstrations; a shorter hesitation stays inside
        its demonstration.
    pause_distance : float
        How far the path must move, in the data's unit (m, rad), to count as motion. Sensor noise is averaged out
        first (see :func:`_pause_segments`); a warning says when it is too large for this distance.
    stamps : {"header", "receive"}
        Times from the header stamps, or from the bag's receive times. With ``"header"``, a bag whose stamps are
        zero (all or some; for /tf, on any moving edge of the chain) falls back to its receive times, with a warning
        naming the bag and topic (and the edges); the other bags keep their stamps.
    orientation : bool
        Keep the orientations of pose, odometry, transform and /tf topics as ``q`` (n, 4), scipy's ``(x, y, z, w)``,
        normalized; ``False`` reads positions only. Quaternions that are all zero (never filled in) are dropped.
    name : str, optional
        The set's name (the LeRobot task); default: the topic (``child_frame`` for ``/tf``) without slashes.

    Returns
    -------
    DemoSet
        One demo per stretch, ``t`` (N_i,) in seconds from its first sample, ``x`` (N_i, d) in metres (joints: rad
        or m), ``q`` (N_i, 4) for oriented kinds; labels ``"<bag>/<k>"``. ``meta`` holds ``source``, ``topic``,
        ``kind``, ``msgtype``, ``unit``, ``time_source`` (``"header"``, ``"receive"`` or ``"mixed"``), ``orientation``
        and ``sources``: per demo, its bag, topic, time range (``start``, ``end``, seconds of the bag's clock) and
        ``time_source``.

    Raises
    ------
    FileNotFoundError
        A bag that does not exist.
    BagError
        Naming the bag and the topic: not a bag; topic absent (the message lists the bag's topics and types); a type
        lfd does not read or another than ``kind``; no /tf chain between the frames; joints absent; a message that
        cannot be read (corrupt); stamps going backwards; no motion.
    """
    if stamps not in ("header", "receive"):
        raise ValueError(f"load_rosbag: stamps must be 'header' or 'receive', got {stamps!r}")
    if kind is not None and kind not in MESSAGE_TYPES:
        raise ValueError(f"load_rosbag: kind must be one of {sorted(MESSAGE_TYPES)}, got {kind!r}")
    by_pause = isinstance(group_by, str) and group_by == "pause"
    if isinstance(group_by, str) and group_by not in ("pause", "bag"):
        raise ValueError(f"load_rosbag: group_by must be 'pause', 'bag' or a list of (start, end), got {group_by!r}")
    if by_pause and not (pause_duration > 0 and pause_distance > 0):
        raise ValueError("load_rosbag: pause_duration and pause_distance must be positive")
    bags = _bag_paths(path)

    with ExitStack() as stack:
        readers = [_open(bag, stack) for bag in bags]  # every bag and topic is checked before any message is read
        topic, kind = _check(readers, bags, topic, kind, frame, child_frame, joints)
        recordings, skipped = [], 0
        for reader, bag in zip(readers, bags, strict=True):
            try:
                if kind == "tf":
                    samples = _read_tf(reader, bag, topic, frame, child_frame, stamps)
                elif kind == "joints":
                    samples, joints, dropped = _read_joints(reader, bag, topic, joints)
                    samples = _choose_clock(samples, stamps, f"rosbag {bag}, topic '{topic}'")
                    skipped += dropped
                else:
                    samples = _choose_clock(_read_poses(reader, topic, kind), stamps, f"rosbag {bag}, topic '{topic}'")
            except BagError:
                raise
            except Exception as error:  # noqa: BLE001 - a corrupt message: rosbags' and the deserializer's own errors
                raise BagError(f"rosbag {bag}, topic '{topic}': a message cannot be read ({type(error).__name__}: "
                               f"{' '.join(str(error).split())})") from None
            recordings.append(samples)

    sources_used = {samples.source for samples in recordings}
    if recordings[0].q is None:
        orientations = "none"
    elif not orientation:
        orientations = "dropped"
    else:  # quaternions never filled in (all zero) are no orientation
        orientations = "q" if all(samples.q.any() for samples in recordings) else "not recorded (zero quaternions)"
    set_name = name or (child_frame if kind == "tf" else topic).strip("/").replace("/", "_")

    demos, sources = [], []
    for bag, samples in zip(bags, recordings, strict=True):
        clock, header = samples.clock, samples.source == "header"
        where = f"rosbag {bag}, topic '{topic}'"
        if len(clock) < 2:
            raise BagError(f"{where}: {len(clock)} message(s); a demonstration needs at least 2")
        backwards = np.flatnonzero(np.diff(clock) < 0)
        if backwards.size:
            i = int(backwards[0]) + 1
            raise BagError(f"{where}: {'header stamps' if header else 'receive times'} go backwards at message {i} "
                           f"({clock[i] / 1e9:.9f} s after {clock[i - 1] / 1e9:.9f} s)")
        seconds = (clock - clock[0]) / 1e9
        if by_pause:
            segments = _pause_segments(seconds, samples.x, pause_duration, pause_distance, f"{bag.name}:{topic}")
            if not segments:
                raise BagError(f"{where}: no motion (the path never moves {pause_distance:g} for long)")
        elif group_by == "bag":
            segments = [slice(0, len(seconds))]
        else:
            segments = _time_segments(seconds, group_by, where)
        stem = bag.stem if bag.suffix == ".bag" else bag.name
        for index, segment in enumerate(segments):
            q = samples.q[segment] if orientations == "q" else None
            try:
                demos.append(Demo(t=seconds[segment] - seconds[segment][0], x=samples.x[segment], q=q,
                                  label=f"{stem}/{index}", normalize=True))
            except DemoError as error:
                raise BagError(f"{where}: {error}") from None
            sources.append({"bag": str(bag), "topic": topic, "start": float(clock[segment][0] / 1e9),
                            "end": float(clock[segment][-1] / 1e9), "time_source": samples.source})
    meta = {
        "source": "rosbag",
        "topic": topic,
        "kind": kind,
        "msgtype": MESSAGE_TYPES[kind][0],
        "unit": "rad or m (per joint)" if kind == "joints" else "m",
        "time_source": sources_used.pop() if len(sources_used) == 1 else "mixed",
        "orientation": orientations,
        "sources": sources,
    }
    if kind == "tf":
        meta.update(frame=frame, child_frame=child_frame)
    if kind == "joints":
        meta.update(joints=list(joints), skipped_messages=skipped)
    return DemoSet(tuple(demos), name=set_name, meta=meta)
