"""Write demonstrations as a LeRobot v3.0 dataset, through lerobot's own writer.

One episode per demonstration, ``task`` = the set's name (LASA shape, AutoLab symbol); an optional barycenter per
set becomes its own episode with task ``"<name>/barycenter"``. Features:

- ``observation.state`` float32 (d,): the positions; for pose demos (with ``q``) float32 (d + 4,), the positions
  and the quaternion, its dimensions named ``..., qx, qy, qz, qw`` (``lerobot_import.QUATERNION_NAMES``), which
  :func:`lfd.datasets.load_lerobot` reads back as ``.x`` and ``.q``; the action is then of that state too.
- ``action`` float32 (d,): the next position (``action="position"``, the last frame repeats its own) or the velocity
  (``action="velocity"``, central differences of the positions, ``np.gradient``).
- ``observation.arc_length`` float32 (1,): when every episode knows it (spatially sampled and re-timed data).
- ``observation.environment_state`` float32 (2,), on request (``environment_state=``): what the skill knows about
  its own progress, so that lerobot's ACT and Diffusion policies, which need an image or an environment state,
  train on a state-only dataset. ``"arc_length"``: (s / S, ||x_N - x||), the normalized arc-length phase and the
  distance left to the episode's last position (the goal); ``"time"``: (t / T, ||x_N - x||), the same with time.

What the action and the environment state hold (``action=``, ``environment_state=``) is stored as their
``features[key]["info"]["mode"]``; a set read back carries it as ``meta["modes"]``, so that a re-export keeps the
action by default, and the action's names are kept only where they still fit (a foreign action is renamed).
Dimension names (``names=``, default x, y, z), ``robot_type`` and the positions' unit (the sets' ``meta["unit"]``, as
``features[key]["info"]["unit"]``, where lerobot keeps its own ``depth_unit``) go into ``meta/info.json``; a set read
by :func:`lfd.datasets.load_lerobot` carries them in its ``meta``, so its re-export has the original's. After
``finalize()``, ``meta/stats.json`` is rewritten with exact statistics over all frames (min, max, mean, std, count and
lerobot's quantiles q01 ... q99), where lerobot itself averages per-episode quantiles.

LeRobot stores one integer rate and writes ``timestamp = frame_index / fps``: every episode must be sampled uniformly
at that rate. Raw AutoLab (1 kHz) and synthetic data are; LASA (each demo its own non-integer rate) and spatially
sampled data are not, so re-time them first (:func:`lfd.retime.retime_set`) or resample them in time
(:func:`lfd.retime.resample_at_rate`).

Safe writing: the export writes into a hidden sibling folder ``.<target>.lfd-partial-*`` and renames it into place
once ``finalize()`` has run; a failure or an interrupt removes that folder. ``overwrite=True`` replaces only a LeRobot
dataset (a folder holding ``meta/info.json``) or an empty folder, anything else is refused and nothing is deleted,
and the old dataset is replaced only by a complete one. A lock file ``.<target>.lfd-lock`` holding the writer's PID
and start time (:mod:`lfd.lock`) refuses a second export to the same target while one runs. A process killed outright
(SIGKILL) may leave a partial folder and its lock behind, never a partial target: the next export to that target
(also one that is then refused) removes them, and puts back a previous dataset that the kill left inside it (a kill
between the two renames of an overwrite).
"""

from __future__ import annotations

import argparse
import contextlib
import logging
import math
import os
import shutil
import sys
import tempfile
import types
import warnings
from collections.abc import Callable, Iterable, Iterator, Mapping, Sequence
from pathlib import Path

import numpy as np

from lfd.datasets.lerobot_import import QUATERNION_NAMES
from lfd.demos import Demo, DemoError, DemoSet

__all__ = ["ACTIONS", "ENVIRONMENT_STATES", "LOADERS", "barycenter_demo", "export_lerobot", "export_main"]

log = logging.getLogger(__name__)

#: What the ``action`` feature holds.
ACTIONS = ("position", "velocity")
#: What ``observation.environment_state`` holds: the phase by arc length or by time, and the distance to the goal.
ENVIRONMENT_STATES = ("arc_length", "time")
_RATE_TOLERANCE = 1e-3  # relative: a demo's mean rate must match fps this closely, and its steps be this even
_PARTIAL = ".lfd-partial-"
_LOCK = ".lfd-lock"
_STATE, _ACTION, _ARC_LENGTH, _ENVIRONMENT = (
    "observation.state", "action", "observation.arc_length", "observation.environment_state")
_PYTHON_HINT = "re-time it (lfd.retime.retime_set) or resample it in time (lfd.retime.resample_at_rate)"
_NUMERIC = ("float16", "float32", "float64", "int8", "int16", "int32", "int64", "uint8", "uint16", "uint32", "bool")


def _check_fps(fps: float) -> int:
    try:
        number = float(fps)
    except (TypeError, ValueError):
        raise ValueError(f"export_lerobot: fps must be a positive integer, got {fps!r}") from None
    if not math.isfinite(number) or number <= 0 or number != round(number):
        raise ValueError(f"export_lerobot: fps must be a positive integer (LeRobot stores one), got {fps!r}")
    return int(round(number))


def _rate(demo: Demo) -> tuple[float, bool]:
    """Mean sampling rate in Hz and whether the steps are even."""
    steps = np.diff(demo.t)
    mean = float(steps.mean())
    if mean <= 0.0:
        return 0.0, False
    return 1.0 / mean, float(np.ptp(steps)) <= _RATE_TOLERANCE * mean


def _matches(demo: Demo, fps: int) -> bool:
    """Whether ``demo`` is sampled uniformly at ``fps``."""
    rate, even = _rate(demo)
    return even and abs(rate - fps) <= _RATE_TOLERANCE * fps


def _episode_fps(episodes: Sequence[tuple[str, str, Demo]], fps: float | None, hint: str = _PYTHON_HINT) -> int:
    """The dataset's rate: ``fps`` checked against every episode, or inferred from the first one.

    ``hint`` says how to fix an episode at another rate (the Python functions, or the command's flags).
    """
    if fps is not None:
        fps = _check_fps(fps)
    for where, _, demo in episodes:
        rate, even = _rate(demo)
        if fps is None and even and rate >= 0.5:
            fps = int(round(rate))
        if fps is None or not _matches(demo, fps):
            wanted = f"fps={fps}" if fps is not None else "an integer fps"
            raise DemoError(
                f"{where}: sampled {'unevenly ' if not even else ''}at {rate:.6g} Hz; LeRobot needs every episode "
                f"at one uniform rate ({wanted}): {hint}"
            )
    return fps


def _as_sets(sets: DemoSet | Iterable[DemoSet]) -> list[DemoSet]:
    """The sets as a list, each checked to be a DemoSet of the first one's dimension; a name used twice warns."""
    sets = [sets] if isinstance(sets, DemoSet) else list(sets)
    if not sets:
        raise DemoError("export_lerobot: no sets of demonstrations to write")
    for demos in sets:
        if isinstance(demos, Demo):
            raise TypeError("export_lerobot: got Demo objects; pass DemoSet objects (the set's name is the task), "
                            "e.g. DemoSet(tuple(demos), name='my-task')")
        if not isinstance(demos, DemoSet):
            raise TypeError(f"export_lerobot: expected DemoSet objects, got {type(demos).__name__}")
        if demos.n_dims != sets[0].n_dims:
            raise DemoError(
                f"export_lerobot: set '{demos.name}' has {demos.n_dims} dimensions but '{sets[0].name}' has "
                f"{sets[0].n_dims}; one dataset needs one state shape"
            )
    names = [demos.name for demos in sets]
    repeated = sorted({name for name in names if names.count(name) > 1})
    if repeated:
        warnings.warn(f"export_lerobot: several sets are named {repeated}; their episodes share one task each",
                      stacklevel=3)
    return sets


def _episodes(sets: Sequence[DemoSet], barycenters: Mapping[str, Demo]) -> list[tuple[str, str, Demo]]:
    """(where, task, demo) for every episode, in writing order: each set's demos, then its barycenter."""
    names = [demos.name for demos in sets]
    unknown = sorted(set(barycenters) - set(names))
    if unknown:
        raise DemoError(f"export_lerobot: barycenters given for {unknown}, which are not among the sets {names}")
    episodes = []
    for demos in sets:
        episodes.extend((f"{demos.where(i)} ('{demo.label}')", demos.name, demo) for i, demo in enumerate(demos))
        if demos.name in barycenters:
            barycenter = barycenters[demos.name]
            if not isinstance(barycenter, Demo) or barycenter.n_dims != demos.n_dims:
                raise DemoError(f"export_lerobot: the barycenter of '{demos.name}' must be a Demo with {demos.n_dims} "
                                "dimensions")
            episodes.append((f"barycenter of '{demos.name}'", f"{demos.name}/barycenter", barycenter))
    return episodes


def _shared(sets: Sequence[DemoSet], key: str):
    """``meta[key]`` when every set that has it agrees (None if none has it); a disagreement is None too."""
    values = [demos.meta.get(key) for demos in sets if demos.meta.get(key) is not None]
    return values[0] if values and all(value == values[0] for value in values) else None


def _unit(sets: Sequence[DemoSet]) -> str | None:
    """The positions' unit, from the sets' ``meta["unit"]``; sets in different units are refused."""
    units = {demos.name: demos.meta.get("unit") for demos in sets if demos.meta.get("unit") is not None}
    if len(set(units.values())) > 1:
        raise DemoError(f"export_lerobot: the sets have different units {units}; one dataset needs one unit")
    return next(iter(units.values()), None)


def _check_names(key: str, names, size: int) -> list[str]:
    if isinstance(names, str) or not isinstance(names, Sequence) or not all(isinstance(n, str) for n in names):
        raise TypeError(f"export_lerobot: names of {key!r} must be a list of strings, got {names!r}")
    if len(names) != size:
        raise ValueError(f"export_lerobot: names of {key!r}: {len(names)} given, but the feature has {size} "
                         "dimension(s)")
    return list(names)


def _features(sets: Sequence[DemoSet], episodes: Sequence[tuple[str, str, Demo]], action: str,
              environment_state: str | None, names: Mapping[str, Sequence[str]]) -> dict:
    """lerobot's feature dictionary, from the data, the sets' metadata (names, unit) and the caller's ``names``."""
    pose = _pose(sets)
    n_dims = sets[0].n_dims + 4 * pose
    with_arc_length = all(demo.s is not None for _, _, demo in episodes)
    if environment_state == "arc_length" and not with_arc_length:
        where = next(where for where, _, demo in episodes if demo.s is None)
        raise DemoError(
            f"export_lerobot: environment_state='arc_length' needs every episode's arc length, and {where} has none "
            "(time-parametrized data): spatially sample it first (lfd.sample_set), or use environment_state='time'"
        )
    carried = {key: value for key, value in (_shared(sets, "names") or {}).items()  # as a dataset read gave them
               if isinstance(value, list) and len(value) == n_dims and all(isinstance(n, str) for n in value)}
    state_names = names.get(_STATE) or carried.get(_STATE)
    if state_names is None:
        size = sets[0].n_dims
        state_names = (["x", "y", "z"][:size] if size <= 3 else [f"x{i}" for i in range(size)]) + list(
            QUATERNION_NAMES) * pose
    state_names = _check_names(_STATE, state_names, n_dims)
    # the action's names as read only where they still mean what is written: the same mode, stored by lfd (a foreign
    # action, e.g. a commanded target, is replaced by lfd's and renamed, so that it never merges with the original)
    same_action = (_shared(sets, "modes") or {}).get(_ACTION) == action
    action_names = names.get(_ACTION) or (carried.get(_ACTION) if _STATE not in names and same_action else None)
    features = {
        _STATE: {"dtype": "float32", "shape": (n_dims,), "names": state_names},
        _ACTION: {"dtype": "float32", "shape": (n_dims,),
                  "names": action_names or [f"{action}.{name}" for name in state_names]},
    }
    if with_arc_length:
        features[_ARC_LENGTH] = {"dtype": "float32", "shape": (1,), "names": ["s"]}
    if environment_state is not None:
        phase = "arc_length_phase" if environment_state == "arc_length" else "time_phase"
        features[_ENVIRONMENT] = {"dtype": "float32", "shape": (2,), "names": [phase, "distance_to_goal"]}
    unknown = sorted(set(names) - set(features))
    if unknown:
        raise ValueError(f"export_lerobot: names given for {unknown}, which are not among the features written "
                         f"{sorted(features)}")
    for key, given in names.items():
        features[key]["names"] = _check_names(key, given, features[key]["shape"][0])
    unit = _unit(sets)
    if unit is not None:
        units = {_STATE: unit, _ACTION: unit if action == "position" else f"{unit}/s", _ARC_LENGTH: unit}
        for key, value in units.items():
            if key in features:
                features[key]["info"] = {"unit": value}
    # what the action and the environment state hold, for a re-export (load_lerobot reads it back as meta["modes"])
    features[_ACTION].setdefault("info", {})["mode"] = action
    if environment_state is not None:
        features[_ENVIRONMENT]["info"] = {"mode": environment_state}
    return features


def _pose(sets: Sequence[DemoSet]) -> bool:
    """Whether the sets hold pose demos (all of them, or none: one dataset needs one state shape)."""
    kinds = {demos.name: demos.has_orientation for demos in sets}
    if len(set(kinds.values())) > 1:
        raise DemoError(f"export_lerobot: some sets carry orientations and some do not {kinds}; one dataset needs one "
                        "state shape")
    return next(iter(kinds.values()))


def _columns(demo: Demo, features: Mapping[str, dict], action: str, environment_state: str | None) -> dict:
    """Each feature's values for the episode, float32 (n_samples, size)."""
    state = demo.x if demo.q is None else np.column_stack([demo.x, demo.q])
    columns = {_STATE: state}
    columns[_ACTION] = np.concatenate([state[1:], state[-1:]]) if action == "position" else np.gradient(
        state, demo.t, axis=0)
    if _ARC_LENGTH in features:
        columns[_ARC_LENGTH] = demo.s[:, None]
    if environment_state is not None:  # the run time computes it the same way (lfd.online.environment)
        from lfd.online.environment import environment_state as state_of

        progress = demo.s if environment_state == "arc_length" else demo.t
        columns[_ENVIRONMENT] = state_of(progress - progress[0], progress[-1] - progress[0], demo.x, demo.x[-1])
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


def _exact_stats(root: Path, features: Mapping[str, dict]) -> None:
    """Rewrite ``meta/stats.json`` with statistics over all frames of each numeric feature.

    min, max, mean, std (population), count and lerobot's quantile keys (``q01`` ... ``q99``, linear interpolation,
    ``numpy.quantile``), each a list over the feature's dimensions, as lerobot writes them.
    """
    import pyarrow.parquet as pq
    from lerobot.datasets.compute_stats import DEFAULT_QUANTILES
    from lerobot.datasets.io_utils import write_stats

    keys = [key for key, feature in features.items() if feature["dtype"] in _NUMERIC]
    tables = [pq.read_table(path, columns=keys) for path in sorted((root / "data").glob("*/*.parquet"))]
    stats = {}
    for key in keys:
        values = np.concatenate([_numeric_column(table.column(key)) for table in tables])
        quantiles = np.quantile(values, DEFAULT_QUANTILES, axis=0)
        stats[key] = {"min": values.min(axis=0), "max": values.max(axis=0), "mean": values.mean(axis=0),
                      "std": values.std(axis=0), "count": np.array([len(values)]),
                      **{f"q{round(q * 100):02d}": quantile for q, quantile in zip(DEFAULT_QUANTILES, quantiles)}}
    write_stats(stats, root)


def _numeric_column(column) -> np.ndarray:
    """A parquet column of scalars or fixed-length lists as float64 (n_frames, size)."""
    column = column.combine_chunks()
    flat = column.flatten() if hasattr(column, "flatten") else column
    return np.asarray(flat, dtype=np.float64).reshape(len(column), -1)


def _replaceable(target: Path, overwrite: bool, flag: str = "overwrite=True", who: str = "export_lerobot") -> None:
    """Refuse ``target`` unless it is free, or ``overwrite`` and a LeRobot dataset or an empty folder."""
    if not os.path.lexists(target):
        return
    prefix = f"{who}: " if who else ""  # the command line's own prefix comes from lfd.cli
    if not overwrite:
        raise FileExistsError(f"{prefix}{target} exists; pass {flag} to replace it")
    if target.is_dir() and ((target / "meta" / "info.json").is_file() or not any(target.iterdir())):
        return
    raise FileExistsError(
        f"{prefix}{target} is not a LeRobot dataset (no meta/info.json) nor an empty folder; {flag} replaces only "
        "those, so nothing was deleted: choose another target"
    )


def _lock_file(target: Path) -> Path:
    return target.parent / f".{target.name}{_LOCK}"


@contextlib.contextmanager
def _lock(target: Path, who: str) -> Iterator[None]:
    """Hold ``.<target>.lfd-lock`` (see :mod:`lfd.lock`) while exporting: a live holder refuses, a dead one's lock
    (its PID gone, or reused by a process started at another time) is taken over."""
    from lfd.lock import Locked, acquire, release

    lock = _lock_file(target)
    try:
        acquire(lock, f"{who}: another export (PID {{pid}}) is writing {target}; wait until it ends (its lock is "
                      f"{lock})")
    except Locked:
        raise
    except OSError as error:
        raise OSError(f"{who}: {error}") from None
    try:
        yield
    finally:
        release(lock)


def _recover(target: str | os.PathLike, who: str = "export_lerobot") -> None:
    """Clear what an export killed outright (SIGKILL) left at ``target``: its stale lock and partial folders.

    A previous dataset inside a partial folder (a kill between the two renames of an overwrite) goes back to
    ``target``. Done before ``target`` is checked, so that a refused export also leaves no debris.

    Raises
    ------
    FileExistsError
        A live export holds the lock.
    """
    target = Path(target).absolute()
    if not target.parent.is_dir():
        return
    if not os.path.lexists(_lock_file(target)) and not any(target.parent.glob(f".{target.name}{_PARTIAL}*")):
        return
    with _lock(target, who):
        _recover_partials(target)


def _recover_partials(target: Path) -> None:
    """Clear the partial folders that exports killed outright left next to ``target`` (the lock is held).

    A previous dataset inside one (a kill between the two renames of an overwrite) goes back to ``target`` when
    ``target`` is missing; the rest is removed.
    """
    for stale in sorted(target.parent.glob(f".{target.name}{_PARTIAL}*")):
        previous = stale / "previous"
        if not os.path.lexists(target) and (previous / "meta" / "info.json").is_file():
            os.rename(previous, target)
            log.warning("restored %s from %s, left by an export interrupted while replacing it", target, stale)
        log.warning("removing %s, left by an interrupted export", stale)
        shutil.rmtree(stale, ignore_errors=True)


def _write(root: Path, repo_id: str, fps: int, features: dict, robot_type: str | None,
           episodes: Sequence[tuple[str, str, Demo]], action: str, environment_state: str | None,
           progress: Callable[[int, int], None] | None) -> None:
    """Create the dataset at ``root``, write every episode with lerobot's writer, finalize it, write exact stats."""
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
    _exact_stats(root, dataset.meta.features)


def export_lerobot(
    sets: DemoSet | Iterable[DemoSet],
    target: str | os.PathLike,
    *,
    fps: float | None = None,
    action: str | None = None,
    environment_state: str | None = None,
    barycenters: Mapping[str, Demo] | None = None,
    names: Mapping[str, Sequence[str]] | None = None,
    robot_type: str | None = None,
    overwrite: bool = False,
    repo_id: str | None = None,
    progress: Callable[[int, int], None] | None = None,
) -> Path:
    """Write demonstrations as a LeRobot v3.0 dataset at ``target``.

    Parameters
    ----------
    sets : DemoSet or iterable of DemoSet
        The groups to write (each demo (N_i, d), one d for all); the set's name is the episodes' task.
    target : path
        The dataset folder to create (its parent is created if needed).
    fps : int, optional
        The rate, Hz; default: the demos' own (they must share one uniform integer rate).
    action : {"position", "velocity"}, optional
        What the ``action`` feature holds: the next position, or the velocity (unit/s); stored as
        ``features["action"]["info"]["mode"]``. Default: the sets' own (``meta["modes"]`` of a dataset that lfd
        wrote and :func:`~lfd.datasets.load_lerobot` read), else ``"position"``.
    environment_state : {"arc_length", "time"}, optional
        Also write ``observation.environment_state`` (2,): the phase (s / S, or t / T, in [0, 1]) and the distance
        left to the episode's last position (the positions' unit). Needed by lerobot's ACT and Diffusion policies
        on a dataset without images. ``"arc_length"`` needs every episode's arc length (spatially sampled data).
        Stored as ``features["observation.environment_state"]["info"]["mode"]``.
    barycenters : mapping of str to Demo, optional
        Per set name, a time-stamped barycenter (e.g. from :func:`barycenter_demo`), written after the set's demos
        with task ``"<name>/barycenter"``.
    names : mapping of str to list of str, optional
        Per feature key, the names of its dimensions, e.g. ``{"observation.state": ["x", "y", "z"]}``. Default:
        the sets' ``meta["names"]`` (a dataset read by :func:`~lfd.datasets.load_lerobot`), else x, y, z (x0, x1, ...
        beyond 3 dimensions); the action's are ``"<action>.<state name>"``, and the names read are kept for the
        action only when its stored mode is ``action`` (a foreign action, whose meaning lfd does not know, is
        written as lfd's and renamed, so that lerobot's ``merge_datasets`` refuses to join it with the original).
    robot_type : str, optional
        Stored in ``meta/info.json``; default the sets' ``meta["robot_type"]``.
    overwrite : bool
        Replace an existing ``target`` (only once the new dataset is complete), if it is a LeRobot dataset or an
        empty folder; anything else is refused.
    repo_id : str, optional
        The dataset's id in its metadata; default ``"lfd/<target folder name>"``.
    progress : callable, optional
        Called as ``progress(episodes_written, episodes_total)`` after each episode.

    Returns
    -------
    Path
        The absolute path of the complete dataset.
    """
    sets = _as_sets(sets)
    if action is None:
        action = (_shared(sets, "modes") or {}).get(_ACTION) or "position"
    if action not in ACTIONS:
        raise ValueError(f"export_lerobot: action must be one of {ACTIONS}, got {action!r}")
    if environment_state is not None and environment_state not in ENVIRONMENT_STATES:
        raise ValueError(f"export_lerobot: environment_state must be one of {ENVIRONMENT_STATES} or None, got "
                         f"{environment_state!r}")
    robot_type = _shared(sets, "robot_type") if robot_type is None else robot_type
    if robot_type is not None and not isinstance(robot_type, str):
        raise TypeError(f"export_lerobot: robot_type must be a string, got {type(robot_type).__name__} "
                        f"{robot_type!r}")
    if names is not None and not isinstance(names, Mapping):
        raise TypeError(f"export_lerobot: names must map feature keys to lists of names, e.g. "
                        f"{{'observation.state': ['x', 'y']}}, got {names!r}")
    episodes = _episodes(sets, dict(barycenters or {}))
    fps = _episode_fps(episodes, fps)
    features = _features(sets, episodes, action, environment_state, dict(names or {}))

    target = Path(target).absolute()
    _recover(target)
    _replaceable(target, overwrite)
    try:
        target.parent.mkdir(parents=True, exist_ok=True)
    except OSError as error:
        raise OSError(f"export_lerobot: cannot write to {target}: {error}") from error
    with _lock(target, "export_lerobot"):
        _recover_partials(target)
        _replaceable(target, overwrite)  # a dataset put back just now counts
        staging = Path(tempfile.mkdtemp(prefix=f".{target.name}{_PARTIAL}", dir=target.parent))
        root, previous = staging / "dataset", staging / "previous"
        try:
            _write(root, repo_id or f"lfd/{target.name}", fps, features, robot_type, episodes, action,
                   environment_state, progress)
            if os.path.lexists(target):
                os.rename(target, previous)
            try:
                os.rename(root, target)
            except BaseException:
                if os.path.lexists(previous) and not os.path.lexists(target):
                    os.rename(previous, target)
                raise
        except BaseException:
            shutil.rmtree(staging, ignore_errors=True)
            raise
        shutil.rmtree(staging, ignore_errors=True)
    log.info("wrote %d episodes at %d Hz to %s", len(episodes), fps, target)
    return target


def barycenter_demo(demos: DemoSet, aligner, fps: float, law=None) -> Demo:
    """The barycenter of a set as a time-stamped demo at ``fps``, ready for :func:`export_lerobot`.

    Parameters
    ----------
    demos : DemoSet
        Raw (time-parametrized) or spatially sampled (with ``.s``) demonstrations.
    aligner : lfd.align.Aligner
        The method that computes the barycenter (M, d).
    fps : float
        Output rate, Hz.
    law : lfd.retime.TimingLaw, optional
        How to time the barycenter path. Default: for spatially sampled demos, demo 0's own timing
        (:class:`~lfd.retime.Demonstrated`) scaled to the barycenter's length; for raw demos, the barycenter's
        points spread evenly over the set's mean duration.

    Returns
    -------
    Demo
        Label ``"<name>/barycenter"``, ``t = j / fps``; ``.s`` set when the barycenter was re-timed as a path
        (along the pose arc length with the ``meta["lam"]`` of pose spatial sampling); ``.q`` for a pose skill.
    """
    from lfd.retime import Demonstrated, resample_at_rate, retime

    alignment = aligner.fit(demos)
    barycenter, q = alignment.barycenter, alignment.barycenter_q  # q: a pose skill's orientations, else None
    label = f"{demos.name}/barycenter"
    spatial = all(demo.s is not None for demo in demos)
    if law is None and not spatial:
        duration = float(np.mean([demo.duration for demo in demos]))
        timed = Demo(t=np.linspace(0.0, duration, barycenter.shape[0]), x=barycenter, label=label, q=q)
        return resample_at_rate(timed, fps)
    if law is None:
        law = Demonstrated.from_demo(demos[0])
    path = Demo(t=np.arange(barycenter.shape[0], dtype=float), x=barycenter, label=label, q=q)
    return retime(path, law, fps, lam=demos.meta.get("lam")).to_demo(label)


#: ``--barycenter`` with no method: the default skill of ``lfd`` (conf/align/softdtw_skill.yaml, docs/skill_accuracy.md)
DEFAULT_BARYCENTER = "default"


def _aligner(method: str, parser: argparse.ArgumentParser, delta: float | None = None):
    import lfd.align as align

    if method == DEFAULT_BARYCENTER:  # soft-DTW on 150 points, gamma = delta^2 of the spatial sampling
        if delta is None:
            parser.error("--barycenter alone (the default skill: soft-DTW on SS samples, gamma = delta^2) needs --ss")
        return align.SoftDTW(gamma=delta**2, n_points=150)

    available = {
        value.name: value
        for value in list(vars(align).values())  # (a lazy import may add names while this runs)
        if isinstance(value, type) and issubclass(value, align.Aligner) and value is not align.Aligner
    }
    if method not in available:
        parser.error(f"--barycenter: unknown method {method!r}; available: {', '.join(sorted(available))}")
    return available[method]()


# ``lfd-export rosbag BAG TARGET`` and ``lfd-export recordings FOLDER TARGET``: a user's own recordings
def _load_rosbag(args: argparse.Namespace) -> list[DemoSet]:
    from lfd.datasets import load_rosbag

    group_by = [list(window) for window in args.windows] if args.windows else (args.split or "pause")
    options = {name: getattr(args, name) for name in ("pause_duration", "pause_distance")
               if getattr(args, name) is not None}
    return [load_rosbag(args.source, args.topic, frame=args.frame, child_frame=args.child_frame, joints=args.joints,
                        group_by=group_by, stamps=args.stamps, orientation=False, **options)]  # positions only


def _load_recordings(args: argparse.Namespace) -> list[DemoSet]:
    from lfd.datasets import load_recordings

    return load_recordings(args.source, columns=args.columns, time=None if args.rate else args.time, rate=args.rate,
                           time_unit=args.time_unit)


def _window(text: str) -> tuple[float, float]:
    """``START:END`` in seconds, for ``--windows``."""
    try:
        start, end = (float(value) for value in text.split(":"))
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not START:END in seconds, e.g. 1.5:6") from None
    if not (math.isfinite(start) and math.isfinite(end) and end > start):
        raise argparse.ArgumentTypeError(f"{text!r}: END must be after START")
    return start, end


#: Sources read from a path given before the target.
SOURCES: dict[str, Callable[[argparse.Namespace], list[DemoSet]]] = {
    "rosbag": _load_rosbag,
    "recordings": _load_recordings,
}


def _source_arguments(parser: argparse.ArgumentParser) -> None:
    """The options of :data:`SOURCES`, and the hidden second positional that makes ``SOURCE TARGET``."""
    parser.add_argument("output", nargs="?", help=argparse.SUPPRESS)
    own = parser.add_argument_group("rosbag BAG TARGET, recordings FOLDER TARGET")
    own.add_argument("--topic", help="rosbag: the topic (default: the bag's one readable topic)")
    own.add_argument("--frame", help="rosbag /tf: parent frame")
    own.add_argument("--child-frame", help="rosbag /tf: recorded frame")
    own.add_argument("--joints", nargs="+", help="rosbag JointState: joint names")
    own.add_argument("--split", choices=["pause", "bag"], help="rosbag: split at pauses (default), or one demo per bag")
    own.add_argument("--windows", nargs="+", type=_window, metavar="START:END",
                     help="rosbag: one demo per time window, seconds from the topic's first stamp in each bag")
    own.add_argument("--stamps", choices=["header", "receive"], default="header",
                     help="rosbag: times from the header stamps (a bag with zero stamps falls back to its receive "
                          "times, with a warning), or from the bag's receive times")
    own.add_argument("--pause-duration", type=float, metavar="S",
                     help="rosbag: a rest longer than this splits demos (default 1 s)")
    own.add_argument("--pause-distance", type=float, metavar="D",
                     help="rosbag: less motion than this is rest, in the data's unit (default 0.001)")
    own.add_argument("--columns", nargs="+", help="recordings: position columns (default: all but the time)")
    own.add_argument("--time", default="t", help="recordings: time column (default t)")
    own.add_argument("--rate", type=float, help="recordings without a time column: sampling rate, Hz")
    own.add_argument("--time-unit", choices=["s", "ms", "us", "ns"], default="s",
                     help="recordings: the time column's unit (default s)")


def _source_and_target(args: argparse.Namespace, parser: argparse.ArgumentParser) -> None:
    """``SOURCE TARGET`` for :data:`SOURCES`, ``TARGET`` alone for the others."""
    if (args.dataset in SOURCES) != (args.output is not None):
        parser.error(f"{' and '.join(SOURCES)} take SOURCE TARGET; the other datasets TARGET only")
    if args.output is not None:
        args.source, args.target = args.target, args.output


def _law(args: argparse.Namespace, parser: argparse.ArgumentParser):
    from lfd.retime import ConstantFeedRate, MinimumJerk, Trapezoidal

    needed = {"constant": ["speed"], "trapezoidal": ["speed", "max_acceleration"], "minimum-jerk": ["duration"]}
    missing = [f"--{name.replace('_', '-')}" for name in needed.get(args.timing, []) if getattr(args, name) is None]
    if missing:
        parser.error(f"--timing {args.timing} needs {' and '.join(missing)}")
    if args.timing == "constant":
        return ConstantFeedRate(args.speed)
    if args.timing == "trapezoidal":
        return Trapezoidal(args.speed, args.max_acceleration)
    if args.timing == "minimum-jerk":
        return MinimumJerk(args.duration)
    return None  # demonstrated: each demo its own


def _load_lasa(args: argparse.Namespace) -> list[DemoSet]:
    from lfd.datasets import load_lasa

    return load_lasa(args.shapes)


def _load_autolab(args: argparse.Namespace) -> list[DemoSet]:
    from lfd.datasets import load_autolab

    return load_autolab(args.root, args.symbols)


def _load_synthetic(args: argparse.Namespace) -> list[DemoSet]:
    from lfd.datasets import make_comanipulation

    return [make_comanipulation(n_demos=args.n_demos, n_samples=args.n_samples, seed=args.seed)]


#: ``lfd-export DATASET ...``: per dataset name, how its sets are loaded from the parsed arguments.
LOADERS: dict[str, Callable[[argparse.Namespace], list[DemoSet]]] = {
    "lasa": _load_lasa,
    "autolab": _load_autolab,
    "synthetic": _load_synthetic,
    **SOURCES,
}

_CLI_HINT = "pass --fps HZ to resample it in time, or --ss DELTA (and --fps) to sample it by arc length and re-time it"


class _Parser(argparse.ArgumentParser):
    """argparse, with a bad flag reported in one line (the usage is one ``--help`` away)."""

    def error(self, message: str):
        self.exit(2, f"{self.prog}: {message} ({self.prog} --help lists the options)\n")


def _parser() -> argparse.ArgumentParser:
    parser = _Parser(prog="lfd-export", description=export_main.__doc__.splitlines()[0])
    parser.add_argument("dataset", choices=sorted(LOADERS))
    parser.add_argument("target", help="dataset folder to create")
    parser.add_argument("--root", help="AutoLab root folder (Panda_CoManipulation_Data)")
    parser.add_argument("--shapes", nargs="+", help="LASA shapes (default: all)")
    parser.add_argument("--symbols", nargs="+", help="AutoLab symbols (default: all found)")
    parser.add_argument("--n-demos", type=int, default=6, help="synthetic: number of demos")
    parser.add_argument("--n-samples", type=int, default=2000, help="synthetic: nominal samples per demo")
    parser.add_argument("--seed", type=int, default=0, help="synthetic: random seed")
    parser.add_argument("--ss", type=float, metavar="DELTA", help="spatial sampling step, in the data's unit")
    parser.add_argument("--timing", choices=["demonstrated", "constant", "trapezoidal", "minimum-jerk"],
                        default="demonstrated", help="timing law after --ss (default: each demo's own)")
    parser.add_argument("--speed", type=float, help="constant feed rate, or trapezoidal maximum speed (unit/s)")
    parser.add_argument("--max-acceleration", type=float, help="trapezoidal maximum acceleration (unit/s^2)")
    parser.add_argument("--duration", type=float, help="minimum-jerk duration (s)")
    parser.add_argument("--fps", type=int, help="output rate in Hz (default: the data's own; 100 after --ss)")
    parser.add_argument("--action", choices=ACTIONS, default="position")
    parser.add_argument("--environment-state", choices=ENVIRONMENT_STATES,
                        help="also write observation.environment_state (phase, distance to the goal) for lerobot's "
                             "ACT/Diffusion policies; arc_length needs --ss")
    parser.add_argument("--names", nargs="+", metavar="NAME", help="names of the position dimensions")
    parser.add_argument("--robot-type", help="robot_type stored in meta/info.json")
    parser.add_argument("--barycenter", metavar="METHOD", nargs="?", const=DEFAULT_BARYCENTER,
                        help="add each set's barycenter: an lfd.align name, or alone lfd's default skill (soft-DTW "
                             "on the SS samples, gamma = delta^2; needs --ss)")
    parser.add_argument("--overwrite", action="store_true",
                        help="replace an existing target (a LeRobot dataset or an empty folder only)")
    _source_arguments(parser)
    return parser


def export_main(argv: Sequence[str] | None = None) -> int:
    """``lfd-export``: write LASA, AutoLab, synthetic, ROS bag or recorded demonstrations as a LeRobot dataset.

    Raw data is written sample for sample when it has a uniform integer rate (AutoLab, synthetic), else resampled in
    time at ``--fps``. With ``--ss DELTA`` the demos are spatially sampled, then re-timed at ``--fps`` (default 100)
    with ``--timing``. ``--barycenter METHOD`` adds each set's barycenter as an episode. A bad flag ends the command
    with one line naming it (exit code 2); bad data or an unusable target raise an exception whose one-line message
    names the file or the flag to change. Warnings are printed as ``lfd-export: warning: ...``, one line each.
    """
    with warnings.catch_warnings():
        warnings.showwarning = _show_warning
        return _export(argv)


def _show_warning(message, category, filename, lineno, file=None, line=None) -> None:  # noqa: ARG001 - the hook's
    print(f"lfd-export: warning: {' '.join(str(message).split())}", file=sys.stderr)


#: Flags that must be positive and finite when given.
_POSITIVE = ("ss", "speed", "max_acceleration", "duration", "pause_duration", "pause_distance", "rate")


def _export(argv: Sequence[str] | None) -> int:
    from lfd.retime import resample_at_rate, retime_set
    from lfd.sampling import sample_set

    parser = _parser()
    args = parser.parse_args(argv)
    _source_and_target(args, parser)
    for name in _POSITIVE:
        value = getattr(args, name)
        if value is not None and not (math.isfinite(value) and value > 0):
            parser.error(f"--{name.replace('_', '-')} must be positive, got {value:g}")
    if args.windows and args.split:
        parser.error("--windows and --split: give one (--windows cuts one demo per window)")
    if args.ss is None and args.timing != "demonstrated":
        parser.error("--timing needs --ss: timing laws apply to arc-length paths")
    if args.fps is not None and args.fps <= 0:
        parser.error(f"--fps must be a positive integer (Hz), got {args.fps}")
    if args.environment_state == "arc_length" and args.ss is None:
        parser.error("--environment-state arc_length needs --ss: raw data has no arc length (or use time)")
    law = _law(args, parser) if args.ss is not None else None
    aligner = _aligner(args.barycenter, parser, args.ss) if args.barycenter else None
    target = Path(args.target).absolute()
    _recover(target, "lfd-export")  # a killed export's lock and partial folder; a dataset it held goes back
    _replaceable(target, args.overwrite, "--overwrite", "")  # before any work

    sets = LOADERS[args.dataset](args)
    if args.names is not None and sets and len(args.names) != sets[0].n_dims:
        parser.error(f"--names: {len(args.names)} given, but the positions have {sets[0].n_dims} dimensions")
    if args.ss is not None:  # arc length first, then the chosen timing law at a fixed rate
        sources = [sample_set(demos, args.ss) for demos in sets]
        fps = args.fps if args.fps is not None else 100
        sets = [retime_set(demos, fps, law) for demos in sources]
    else:  # raw: sample for sample when the rate allows, else resampled in time at --fps
        sources = sets
        fps = args.fps if args.fps is not None else _episode_fps(
            [(demos.where(i), demos.name, demo) for demos in sets for i, demo in enumerate(demos)], None, _CLI_HINT)
        sets = [demos.map(lambda demo: demo if _matches(demo, fps) else resample_at_rate(demo, fps)) for demos in sets]
    barycenters = {demos.name: barycenter_demo(demos, aligner, fps, law) for demos in sources} if aligner else {}
    path = export_lerobot(sets, target, fps=fps, action=args.action, environment_state=args.environment_state,
                          barycenters=barycenters, names={_STATE: args.names} if args.names else None,
                          robot_type=args.robot_type, overwrite=args.overwrite)
    print(f"wrote {sum(len(demos) for demos in sets) + len(barycenters)} episodes to {path}", file=sys.stderr)
    return 0
