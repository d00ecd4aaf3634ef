"""Writing the frames: each episode's columns, through lerobot's own writer, then exact statistics.

The columns of an episode (:mod:`lfd.lerobot.export` says what each feature holds) are computed once, as float32
(n_samples, size) arrays, and handed to lerobot frame by frame (``add_frame``, ``save_episode``, ``finalize``), with
two of lerobot's slow paths skipped on this writer only (:func:`_fast_writer`). ``meta/stats.json`` is then rewritten
over all frames (:func:`lfd.lerobot.stats.write_exact_stats`).
"""

from __future__ import annotations

import contextlib
import types
from collections.abc import Callable, Iterator, Mapping, Sequence
from pathlib import Path

import numpy as np

from lfd.demos import Demo
from lfd.lerobot.features import ACTION, ARC_LENGTH, ENVIRONMENT, STATE
from lfd.lerobot.stats import write_exact_stats

__all__ = ["write_dataset"]


def _columns(demo: Demo, features: Mapping[str, dict], action: str, environment_state: str | None) -> dict:
    """Each feature's values for the episode, float32 (n_samples, size)."""
    state = demo.x if demo.q is None else np.column_stack([demo.x, demo.q])
    columns = {STATE: state}
    columns[ACTION] = np.concatenate([state[1:], state[-1:]]) if action == "position" else np.gradient(
        state, demo.t, axis=0)
    if ARC_LENGTH in features:
        columns[ARC_LENGTH] = demo.s[:, None]
    if environment_state is not None:  # the run time computes it the same way (RuntimeEnvironmentState)
        from lfd.lerobot.environment import environment_state as state_of

        progress = demo.s if environment_state == "arc_length" else demo.t
        columns[ENVIRONMENT] = state_of(progress - progress[0], progress[-1] - progress[0], demo.x, demo.x[-1])
    return {key: np.ascontiguousarray(values, dtype=np.float32) for key, values in columns.items()}


@contextlib.contextmanager
def _fast_writer(dataset) -> Iterator[None]:
    """Skip two slow paths of lerobot's writer, on this one dataset object only, until the export ends.

    - lerobot 0.6.1's ``save_episode`` runs ``embed_images`` (a row-by-row ``datasets.map`` of
      ``embed_table_storage``, about 1 ms a frame) even when no feature is an image; for numeric features the identity
      gives the same table. This writer gets its own copy of ``_save_episode_data`` whose ``embed_images`` is the
      identity; lerobot's module and every other writer keep the real one.
    - ``save_episode`` looks up every frame's task in a pandas index (about 0.25 ms a frame); a task's index never
      changes once assigned, so this metadata object remembers known answers.
    """
    writer, meta = dataset.writer, dataset.meta
    method = type(writer)._save_episode_data
    images = any(feature["dtype"] in ("image", "video") for feature in meta.features.values())
    if not images and "embed_images" in method.__code__.co_names:
        namespace = {**method.__globals__, "embed_images": lambda table: table}
        copy = types.FunctionType(method.__code__, namespace, method.__name__, method.__defaults__,
                                  method.__closure__)
        writer._save_episode_data = types.MethodType(copy, writer)
    lookup, known = meta.get_task_index, {}

    def get_task_index(task: str) -> int | None:
        if task not in known:
            index = lookup(task)
            if index is None:
                return None
            known[task] = index
        return known[task]

    meta.get_task_index = get_task_index
    try:
        yield
    finally:
        vars(writer).pop("_save_episode_data", None)
        vars(meta).pop("get_task_index", None)


def write_dataset(root: Path, repo_id: str, fps: int, features: dict, robot_type: str | None,
                  episodes: Sequence[tuple[str, str, Demo]], action: str, environment_state: str | None,
                  progress: Callable[[int, int], None] | None) -> None:
    """Create the dataset at ``root``, write every episode with lerobot's writer, finalize it, write exact stats.

    Parameters
    ----------
    root : Path
        The folder to create (it must not exist).
    repo_id : str
        The dataset's id in its metadata.
    fps : int
        The rate, Hz, at which every episode is sampled.
    features : dict
        lerobot's feature dictionary (:func:`lfd.lerobot.features.feature_dictionary`).
    robot_type : str or None
        Stored in ``meta/info.json``.
    episodes : sequence of (str, str, Demo)
        ``(where, task, demo)``, in writing order.
    action, environment_state : str, str or None
        What the action and the environment state hold.
    progress : callable or None
        Called as ``progress(episodes_written, episodes_total)`` after each episode.
    """
    from lerobot.datasets.lerobot_dataset import LeRobotDataset

    dataset = LeRobotDataset.create(
        repo_id, fps, features, root=root, robot_type=robot_type, use_videos=False, video_backend="pyav"
    )
    try:
        with _fast_writer(dataset):
            for done, (_, task, demo) in enumerate(episodes, start=1):
                columns = _columns(demo, features, action, environment_state)
                for i in range(demo.n_samples):
                    frame = {key: values[i] for key, values in columns.items()}
                    frame["task"] = task
                    dataset.add_frame(frame)
                dataset.save_episode()
                if progress is not None:
                    progress(done, len(episodes))
    except BaseException:
        with contextlib.suppress(Exception):  # close its files now, so that no later garbage collection writes
            dataset.finalize()
        raise
    dataset.finalize()
    write_exact_stats(root, dataset.meta.features)

