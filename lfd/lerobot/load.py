"""Read the episodes of a LeRobot dataset as ragged demonstrations, from its tables only.

Each episode becomes a :class:`~lfd.demos.Demo`: ``t`` from the ``timestamp`` column (s), ``x`` from a 1-D numeric
state feature (``observation.state`` by default), ``s`` from ``observation.arc_length`` when the dataset has it (as
written by :func:`lfd.lerobot.export_lerobot`), and ``q`` from the state's last four dimensions when they are named
:data:`~lfd.lerobot.features.QUATERNION_NAMES` (a pose state, xyz + quaternion). Episodes are grouped by task into
one :class:`~lfd.demos.DemoSet` per task, so every pipeline stage runs on a user's LeRobot data.

The metadata is read by lerobot's :class:`~lerobot.datasets.dataset_metadata.LeRobotDatasetMetadata`, the frames by
pyarrow from the data parquet files, a handful of columns only: no video is opened, needed or downloaded, so a
dataset without its ``videos/`` folder imports, and a Hub dataset costs its metadata and tables.
"""

from __future__ import annotations

import os
import re
import warnings
from pathlib import Path

import numpy as np

from lfd.demos import Demo, DemoError, DemoSet
from lfd.lerobot.features import ACTION, ARC_LENGTH, ENVIRONMENT, QUATERNION_NAMES, STATE

__all__ = ["load_lerobot", "split_pose"]

_NUMERIC = ("float16", "float32", "float64", "int8", "int16", "int32", "int64", "uint8", "uint16", "uint32")
_REPO_ID = re.compile(r"[A-Za-z0-9][\w.-]*/[\w.-]*[A-Za-z0-9_]")  # namespace/name, as the Hub spells it


def _locate(root_or_repo_id: str | os.PathLike, root: str | os.PathLike | None) -> tuple[str, Path | None, bool]:
    """(repo_id, local folder, whether the Hub may be asked): a path is read in place, only ``namespace/name`` goes
    to the Hub.

    A path object, an existing path, or a string that looks like one (absolute, ``./``, ``~``, more separators than
    ``namespace/name``) is a local dataset, and a missing one is an error here. With ``root``, the first argument is
    the repo id and ``root`` its local copy.
    """
    if root is not None:
        return str(root_or_repo_id), Path(root), True
    text = os.fspath(root_or_repo_id)
    if isinstance(root_or_repo_id, os.PathLike) or os.path.lexists(text) or not _REPO_ID.fullmatch(text):
        path = Path(text).expanduser()
        if not (path / "meta" / "info.json").is_file():
            why = "" if not path.exists() else (": no meta/info.json in it" if path.is_dir() else ": not a folder")
            raise FileNotFoundError(f"no LeRobot dataset at {path.absolute()}{why}")
        return f"local/{path.absolute().name}", path, False
    return text, None, True


def _metadata(repo_id: str, local: Path | None, hub: bool):
    """lerobot's metadata of the dataset; a Hub id it cannot fetch is a FileNotFoundError that says where it looked."""
    from lerobot.datasets.dataset_metadata import LeRobotDatasetMetadata

    if not hub:
        return LeRobotDatasetMetadata(repo_id, root=local)
    try:
        return LeRobotDatasetMetadata(repo_id, root=local)
    except OSError as error:  # offline, not found, no network: huggingface_hub's errors are OSErrors
        reason = str(error).strip().splitlines()[0] if str(error).strip() else type(error).__name__
        raise FileNotFoundError(
            f"LeRobot dataset '{repo_id}': no folder ./{repo_id} here and the Hub did not give it ({reason}); "
            f"write ./{repo_id} or an absolute path for a local folder"
        ) from error


def _data_files(meta, repo_id: str, local: Path | None, hub: bool, episodes) -> list[Path]:
    """The data parquet files holding ``episodes``; a Hub dataset's missing ones are downloaded (tables only)."""
    names = sorted({str(meta.get_data_file_path(episode)) for episode in episodes})
    base = Path(meta.root)
    missing = [name for name in names if not (base / name).is_file()]
    if missing and not hub:
        raise FileNotFoundError(f"no LeRobot dataset at {local.absolute()}: it lacks {missing[0]}")
    if missing:
        from huggingface_hub import snapshot_download
        from lerobot.utils.constants import HF_LEROBOT_HUB_CACHE

        where = {"local_dir": local} if local is not None else {"cache_dir": HF_LEROBOT_HUB_CACHE}
        base = Path(snapshot_download(repo_id, repo_type="dataset", revision=meta.revision, allow_patterns=missing,
                                      **where))
    return [base / name for name in names]


def _check_feature(features: dict, key: str, where: str) -> int:
    """The state dimension of feature ``key``, or an error that lists the keys there are."""
    if key not in features:
        raise DemoError(f"{where}: no feature {key!r}; it has {sorted(features)}")
    feature = features[key]
    shape, dtype = tuple(feature.get("shape") or ()), feature.get("dtype")
    if dtype not in _NUMERIC or len(shape) != 1 or shape[0] < 1:
        raise DemoError(
            f"{where}: feature {key!r} has dtype {dtype!r} and shape {shape}; a state must be numeric with shape "
            "(n_dims,)"
        )
    return int(shape[0])


def _check_episodes(episodes, total: int, where: str) -> list[int] | None:
    if episodes is None:
        return None
    wrong = [episode for episode in episodes
             if isinstance(episode, bool) or not isinstance(episode, int | np.integer)]
    if wrong:
        raise ValueError(f"{where}: episodes must be integer indices, got {wrong}")
    episodes = sorted({int(episode) for episode in episodes})
    outside = [episode for episode in episodes if not 0 <= episode < total]
    if outside or not episodes:
        raise ValueError(f"{where}: episodes {outside or episodes} are not among its {total} (0..{total - 1})")
    return episodes


def _column(table, key: str, n_dims: int, where: str) -> np.ndarray:
    """A numeric column of the arrow table as (n_frames, n_dims) float64."""
    column = table.column(key).combine_chunks()
    values = np.asarray(column.flatten() if hasattr(column, "flatten") else column, dtype=np.float64)
    if values.size != len(column) * n_dims:
        raise DemoError(f"{where}: feature {key!r} holds {values.size} values for {len(column)} frames, not "
                        f"{n_dims} per frame as its metadata says")
    return values.reshape(len(column), n_dims)


def split_pose(state: np.ndarray, names) -> tuple[np.ndarray, np.ndarray | None]:
    """A state (n, k) as positions and orientations: ``(state[:, :-4], state[:, -4:])`` when its last names are
    :data:`QUATERNION_NAMES`, else ``(state, None)``."""
    if names is not None and len(names) > 4 and tuple(names[-4:]) == QUATERNION_NAMES:
        return state[:, :-4], state[:, -4:]
    return state, None


def load_lerobot(
    root_or_repo_id: str | os.PathLike,
    state_key: str = "observation.state",
    episodes: list[int] | None = None,
    group_by: str | None = "task",
    root: str | os.PathLike | None = None,
) -> list[DemoSet]:
    """Load the episodes of a LeRobot dataset as demonstrations grouped by task.

    Parameters
    ----------
    root_or_repo_id : str or path
        A local dataset folder, or a Hub repo id ``namespace/name`` (then ``root`` is where lerobot keeps it;
        without a local copy its metadata and data tables are downloaded, never its videos, unless
        ``HF_HUB_OFFLINE=1``). A path object, an existing path, or a string that looks like a path (absolute,
        ``./``, more than one ``/``) is a folder: a missing one raises "no LeRobot dataset at PATH".
    state_key : str
        The feature holding the positions, 1-D numeric with shape (n_dims,).
    episodes : list of int, optional
        Episode indices to read; default all.
    group_by : {"task", None}
        ``"task"``: one set per task, named after it, in order of first appearance; an episode goes to the task of
        its first frame (an episode holding several tasks warns once). ``None``: a single set named after the
        dataset.
    root : path, optional
        The local folder of ``root_or_repo_id`` when that is a repo id.

    Returns
    -------
    list of DemoSet
        Demos labelled ``"<set name>/<i>"`` (i counts within the set, in episode order), ``t`` (N_i,) the episode's
        timestamps in s, ``x`` (N_i, n_dims), ``s`` when ``observation.arc_length`` exists, ``q`` (N_i, 4) for a
        pose state (:func:`split_pose`; normalized, as float32 storage leaves norms ~1e-7 off 1). ``meta`` has
        ``source="lerobot"``, ``repo_id``, ``root``, ``fps``, ``state_key``, ``episode_index`` (per demo),
        ``robot_type``, ``names`` (``{"observation.state": ..., "action": ...}``, the dimension names the dataset
        gives), ``unit`` (the state's ``info["unit"]``, or None) and ``modes`` (``{"action": ...,
        "observation.environment_state": ...}``: what lfd's export stored them to hold, None for a dataset that lfd
        did not write), which a re-export with :func:`~lfd.lerobot.export_lerobot` writes back.
    """
    import pyarrow as pa
    import pyarrow.parquet as pq

    if group_by not in ("task", None):
        raise ValueError(f"load_lerobot: group_by must be 'task' or None, got {group_by!r}")
    repo_id, local, hub = _locate(root_or_repo_id, root)
    where = f"LeRobot dataset '{local if local is not None else repo_id}'"
    meta = _metadata(repo_id, local, hub)
    n_dims = _check_feature(meta.features, state_key, where)
    episodes = _check_episodes(episodes, meta.total_episodes, where)
    files = _data_files(meta, repo_id, local, hub, episodes if episodes is not None else range(meta.total_episodes))

    with_arc = ARC_LENGTH in meta.features
    columns = ["episode_index", "frame_index", "timestamp", "task_index", state_key] + [ARC_LENGTH] * with_arc
    filters = None if episodes is None else [("episode_index", "in", episodes)]
    table = pa.concat_tables([pq.read_table(path, columns=columns, filters=filters) for path in files])
    episode_index = table.column("episode_index").to_numpy()
    order = np.lexsort((table.column("frame_index").to_numpy(), episode_index))
    positions, orientations = split_pose(_column(table, state_key, n_dims, where)[order],
                                         meta.features[state_key].get("names"))
    times = table.column("timestamp").to_numpy().astype(np.float64)[order]
    arcs = _column(table, ARC_LENGTH, 1, where)[order, 0] if with_arc else None
    task_index = table.column("task_index").to_numpy()[order]
    episode_index = episode_index[order]
    starts = np.flatnonzero(np.diff(episode_index, prepend=-1))
    stops = np.append(starts[1:], episode_index.size)

    tasks = {} if meta.tasks is None else {
        int(index): task for task, index in zip(meta.tasks.index, meta.tasks["task_index"], strict=True)}
    name = repo_id.split("/")[-1]
    groups: dict[str, list[tuple[int, slice]]] = {}
    mixed = []
    for start, stop in zip(starts, stops, strict=True):
        index = int(episode_index[start])
        if np.any(task_index[start:stop] != task_index[start]):
            mixed.append(index)
        group = tasks.get(int(task_index[start]), name) if group_by == "task" else name
        groups.setdefault(group, []).append((index, slice(start, stop)))
    if mixed and group_by == "task":
        warnings.warn(f"{where}: {len(mixed)} episode(s) hold several tasks (episodes {mixed[:5]}"
                      f"{' ...' if len(mixed) > 5 else ''}); each goes to the task of its first frame", stacklevel=2)

    def mode(key: str) -> str | None:  # what lfd's export stored the feature to hold; None for a foreign dataset
        info = meta.features.get(key, {}).get("info")
        return info.get("mode") if isinstance(info, dict) else None

    carried = {"robot_type": meta.robot_type,
               "names": {STATE: meta.features[state_key].get("names"),
                         ACTION: meta.features.get(ACTION, {}).get("names")},
               "unit": (meta.features[state_key].get("info") or {}).get("unit"),
               "modes": {ACTION: mode(ACTION), ENVIRONMENT: mode(ENVIRONMENT)}}
    sets = []
    for group, members in groups.items():
        demos = []
        for i, (index, rows) in enumerate(members):
            try:
                demos.append(Demo(t=times[rows], x=positions[rows], label=f"{group}/{i}",
                                  s=None if arcs is None else arcs[rows],
                                  q=None if orientations is None else orientations[rows], normalize=True))
            except DemoError as error:
                raise DemoError(f"{where}: episode {index} (task {group!r}): {str(error).split(': ', 1)[1]}") from None
        meta_info = {"source": "lerobot", "repo_id": repo_id, "root": str(meta.root), "fps": meta.fps,
                     "state_key": state_key, "episode_index": [index for index, _ in members], **carried}
        sets.append(DemoSet(tuple(demos), name=group, meta=meta_info))
    return sets
