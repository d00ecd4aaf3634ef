"""Read the episodes of a LeRobot dataset as ragged demonstrations, through lerobot's own reader.

Each episode becomes a :class:`~lfd.demos.Demo`: ``t`` from the ``timestamp`` column (s), ``x`` from a 1-D numeric
state feature (``observation.state`` by default), ``s`` from ``observation.arc_length`` when the dataset has it (as
written by :func:`lfd.datasets.lerobot_export.export_lerobot`). Episodes are grouped by task into one
:class:`~lfd.demos.DemoSet` per task, so every pipeline stage runs on a user's LeRobot data.
"""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np

from lfd.demos import Demo, DemoError, DemoSet

__all__ = ["load_lerobot"]

_ARC_LENGTH = "observation.arc_length"
_NUMERIC = ("float16", "float32", "float64", "int8", "int16", "int32", "int64", "uint8", "uint16", "uint32")


def _locate(root_or_repo_id: str | os.PathLike, root: str | os.PathLike | None) -> tuple[str, Path | None]:
    """(repo_id, root): a local folder is read in place; anything else is a Hub id, looked up by lerobot."""
    if root is not None:
        return str(root_or_repo_id), Path(root)
    path = Path(root_or_repo_id)
    if path.is_dir():
        return f"local/{path.name}", path
    return str(root_or_repo_id), None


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


def _column(table, key: str, n_dims: int, where: str) -> np.ndarray:
    """A numeric column of the arrow table as (n_frames, n_dims) float64."""
    column = table.column(key).combine_chunks()
    values = np.asarray(column.flatten() if hasattr(column, "flatten") else column, dtype=np.float64)
    if values.size != len(column) * n_dims:
        raise DemoError(f"{where}: feature {key!r} holds {values.size} values for {len(column)} frames, not "
                        f"{n_dims} per frame as its metadata says")
    return values.reshape(len(column), n_dims)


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
        A local dataset folder, or a Hub repo id (then ``root`` is where lerobot keeps it; without a local copy
        lerobot downloads it, unless ``HF_HUB_OFFLINE=1``).
    state_key : str
        The feature holding the positions, 1-D numeric with shape (n_dims,).
    episodes : list of int, optional
        Episode indices to read; default all.
    group_by : {"task", None}
        ``"task"``: one set per task (an episode's first task), named after it, in order of first appearance.
        ``None``: a single set named after the dataset.
    root : path, optional
        The local folder of ``root_or_repo_id`` when that is a repo id.

    Returns
    -------
    list of DemoSet
        Demos labelled ``"<set name>/<i>"`` (i counts within the set, in episode order), ``t`` (N_i,) the episode's
        timestamps in s, ``x`` (N_i, n_dims), ``s`` when ``observation.arc_length`` exists. ``meta`` has
        ``source="lerobot"``, ``repo_id``, ``root``, ``fps``, ``state_key`` and ``episode_index`` (per demo).
    """
    from lerobot.datasets.dataset_metadata import LeRobotDatasetMetadata
    from lerobot.datasets.lerobot_dataset import LeRobotDataset

    if group_by not in ("task", None):
        raise ValueError(f"load_lerobot: group_by must be 'task' or None, got {group_by!r}")
    repo_id, local = _locate(root_or_repo_id, root)
    where = f"LeRobot dataset '{local if local is not None else repo_id}'"
    if local is not None and not (local / "meta" / "info.json").is_file():
        raise FileNotFoundError(f"{where}: no meta/info.json; not a LeRobot v3.0 dataset folder")
    meta = LeRobotDatasetMetadata(repo_id, root=local)
    n_dims = _check_feature(meta.features, state_key, where)
    if episodes is not None:
        episodes = sorted({int(episode) for episode in episodes})
        outside = [episode for episode in episodes if not 0 <= episode < meta.total_episodes]
        if outside or not episodes:
            raise ValueError(f"{where}: episodes {outside or episodes} are not among its {meta.total_episodes} "
                             f"(0..{meta.total_episodes - 1})")

    dataset = LeRobotDataset(repo_id, root=local, episodes=episodes, video_backend="pyav")
    table = dataset.hf_dataset.data
    episode_index = table.column("episode_index").to_numpy()
    order = np.lexsort((table.column("frame_index").to_numpy(), episode_index))
    positions = _column(table, state_key, n_dims, where)[order]
    times = table.column("timestamp").to_numpy().astype(np.float64)[order]
    arcs = _column(table, _ARC_LENGTH, 1, where)[order, 0] if _ARC_LENGTH in meta.features else None
    episode_index = episode_index[order]
    starts = np.flatnonzero(np.diff(episode_index, prepend=-1))
    bounds = zip(starts, np.append(starts[1:], episode_index.size), strict=True)

    tasks = {int(row["episode_index"]): row["tasks"] for row in meta.episodes}
    groups: dict[str, list[tuple[int, slice]]] = {}
    name = repo_id.split("/")[-1]
    for start, stop in bounds:
        index = int(episode_index[start])
        group = (tasks[index][0] if tasks[index] else name) if group_by == "task" else name
        groups.setdefault(group, []).append((index, slice(start, stop)))

    sets = []
    for group, members in groups.items():
        demos = []
        for i, (index, rows) in enumerate(members):
            try:
                demos.append(Demo(t=times[rows], x=positions[rows], label=f"{group}/{i}",
                                  s=None if arcs is None else arcs[rows]))
            except DemoError as error:
                raise DemoError(f"{where}: episode {index} (task {group!r}): {str(error).split(': ', 1)[1]}") from None
        meta_info = {"source": "lerobot", "repo_id": repo_id, "root": str(dataset.root), "fps": dataset.fps,
                     "state_key": state_key, "episode_index": [index for index, _ in members]}
        sets.append(DemoSet(tuple(demos), name=group, meta=meta_info))
    return sets
