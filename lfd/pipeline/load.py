"""Load stages: each returns the groups of demonstrations a run works on (one DemoSet per shape or symbol).

A load stage is a plain callable ``stage() -> list[DemoSet]``; it checks what it can (a dataset root that is missing)
when it is built, so that a bad path stops a run before any work starts, with the loader's own message.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any

from lfd._arguments import count
from lfd.demos import DemoSet

__all__ = ["LoadAutolab", "LoadLasa", "LoadLerobot", "LoadRecordings", "LoadRosbag", "LoadSynthetic"]


def _names(values: str | Sequence[str] | None) -> list[str] | None:
    if values is None:
        return None
    if isinstance(values, str | int):
        return [str(values)]
    return [str(value) for value in values]


class LoadLasa:
    """The LASA handwriting shapes (:func:`lfd.datasets.load_lasa`), one group per shape.

    Parameters
    ----------
    shapes : str or list of str, optional
        Shape names; all 30 when omitted.
    scale : {"unit", None}
        ``"unit"`` scales each shape into the unit box (the paper's ``delta = 0.02`` assumes it).
    """

    name = "lasa"

    def __init__(self, shapes: str | Sequence[str] | None = None, scale: str | None = "unit") -> None:
        self.shapes = _names(shapes)
        self.scale = scale

    def __call__(self) -> list[DemoSet]:
        from lfd.datasets import load_lasa

        return load_lasa(self.shapes, scale=self.scale)


class LoadAutolab:
    """The AutoLab co-manipulation symbols (:func:`lfd.datasets.load_autolab`), one group per symbol.

    Parameters
    ----------
    root : str, optional
        Folder holding ``Panda_CoManipulation_Data/NN/symbol_data.mat`` (the loader's default when omitted:
        ``$LFD_AUTOLAB_ROOT``, else symbol 17 shipped with lfd). A folder that is missing stops the stage's construction.
    symbols : str or list of str, optional
        Symbols such as ``"17"``; every symbol found when omitted.
    """

    name = "autolab"

    def __init__(self, root: str | None = None, symbols: str | Sequence[str] | None = None) -> None:
        self.root = None if root is None else str(root)
        self.symbols = _names(symbols)
        if self.root is not None and not Path(self.root).is_dir():
            self()  # the loader says what is missing and where to get it

    def __call__(self) -> list[DemoSet]:
        from lfd.datasets import load_autolab

        return load_autolab(self.root, symbols=self.symbols)


class LoadSynthetic:
    """Synthetic co-manipulation groups with a known true path (:func:`lfd.datasets.make_comanipulation`).

    Parameters
    ----------
    n_sets : int
        Number of groups, drawn with seeds ``seed, seed + 1, ...``.
    n_demos : int
        Demonstrations per group.
    seed : int
        Seed of the first group.
    paths : list of str, optional
        One group per named path instead (:func:`~lfd.datasets.make_path_sets`, seeds ``seed, seed + 1, ...``);
        then ``n_sets`` must be 1 and ``path`` is not given.
    **options
        Passed to :func:`~lfd.datasets.make_comanipulation` (noise, pauses, ...).
    """

    name = "synthetic"

    def __init__(
        self, n_sets: int = 1, n_demos: int = 6, seed: int = 0, paths: Sequence[str] | None = None, **options: Any
    ) -> None:
        self.n_sets = count("n_sets", n_sets, 1)
        self.n_demos = count("n_demos", n_demos, 1)
        self.seed = int(seed)
        self.paths = None if paths is None else [str(path) for path in paths]
        self.options = dict(options)
        if "n_samples" in self.options:
            self.options["n_samples"] = count("n_samples", self.options["n_samples"], 2)
        if self.paths is not None and (self.n_sets != 1 or "path" in self.options):
            raise ValueError("synthetic dataset: give paths (one group each) or path with n_sets, not both")

    def __call__(self) -> list[DemoSet]:
        from lfd.datasets import make_comanipulation, make_path_sets

        if self.paths is not None:
            return make_path_sets(self.paths, seed=self.seed, n_demos=self.n_demos, **self.options)
        groups = []
        for index in range(self.n_sets):
            demos = make_comanipulation(n_demos=self.n_demos, seed=self.seed + index, **self.options)
            if self.n_sets > 1:
                demos = demos.replace_demos(demos.demos, name=f"{demos.name}-{self.seed + index}")
            groups.append(demos)
        return groups


class LoadLerobot:
    """The episodes of a LeRobot dataset (:func:`lfd.lerobot.load_lerobot`), grouped as the loader groups them.

    Parameters
    ----------
    repo_id : str
        The dataset's id, e.g. ``"lfd/lasa-angle"``.
    root : str, optional
        Local copy of the dataset.
    **options
        Passed to :func:`~lfd.lerobot.load_lerobot` (which features hold the positions, ...).
    """

    name = "lerobot"

    def __init__(self, repo_id: str, root: str | None = None, **options: Any) -> None:
        self.repo_id = repo_id
        self.root = None if root is None else str(root)
        self.options = dict(options)
        if self.root is not None and not Path(self.root).is_dir():
            raise FileNotFoundError(f"LeRobot dataset '{repo_id}': root folder {self.root} does not exist")

    def __call__(self) -> list[DemoSet]:
        from lfd.lerobot import load_lerobot

        loaded = load_lerobot(self.repo_id, root=self.root, **self.options)
        return [loaded] if isinstance(loaded, DemoSet) else list(loaded)


class LoadRosbag:
    """The demonstrations on one topic of a ROS bag, or a folder of bags (:func:`lfd.datasets.load_rosbag`): one group.

    The bags, the topic, its type and the frames are checked when the stage is built (the bags' indexes only), so a
    bad path or topic stops a run before any work starts.

    Parameters
    ----------
    path : str
        A ROS 1 ``.bag``, a ROS 2 bag folder, or a folder of bags (``None``, the config's default, builds a stage
        that asks for it when run).
    topic : str, optional
        The topic; default: the bag's one topic that lfd reads.
    group_by : "pause", "bag" or list of [start, end]
        How demonstrations are split (see :func:`~lfd.datasets.load_rosbag`).
    **options
        Passed to :func:`~lfd.datasets.load_rosbag` (kind, frame, child_frame, joints, pause_duration, ...).
    """

    name = "rosbag"

    def __init__(self, path: str | None = None, topic: str | None = None, group_by: Any = "pause",
                 **options: Any) -> None:
        from lfd.datasets.rosbag import check_rosbag

        self.path = None if path is None else str(path)
        self.topic = topic
        self.group_by = group_by if isinstance(group_by, str) else [list(map(float, pair)) for pair in group_by]
        self.options = {key: value for key, value in options.items() if value is not None}
        if self.path is not None:
            check_rosbag(self.path, self.topic, **{key: self.options.get(key) for key in ("kind", "frame", "child_frame",
                                                                                         "joints")})

    def __call__(self) -> list[DemoSet]:
        from lfd.datasets import load_rosbag

        if self.path is None:
            raise ValueError("dataset=rosbag: name the bag, dataset.path=<.bag file, ROS 2 bag folder, folder of bags>")
        return [load_rosbag(self.path, self.topic, group_by=self.group_by, **self.options)]


class LoadRecordings:
    """A folder of CSV, ``.npz`` or Parquet recordings (:func:`lfd.datasets.load_recordings`), one group per sub-folder.

    Parameters
    ----------
    folder : str
        The folder; a missing one stops the stage's construction (``None``, the config's default, builds a stage that
        asks for it when run).
    columns : list of str, optional
        The position columns; default: all but the time column.
    time : str or None
        The time column; ``None`` with ``rate`` for files without one.
    rate : float, optional
        Sampling rate in Hz, when ``time`` is ``None``.
    time_unit : {"s", "ms", "us", "ns"}
        The time column's unit.
    """

    name = "recordings"

    def __init__(self, folder: str | None = None, columns: Sequence[str] | None = None, time: str | None = "t",
                 rate: float | None = None, time_unit: str = "s") -> None:
        self.folder = None if folder is None else str(folder)
        self.options = {"columns": _names(columns), "time": time, "rate": rate, "time_unit": time_unit}
        if self.folder is not None and not Path(self.folder).is_dir():
            self()  # the loader names what is missing

    def __call__(self) -> list[DemoSet]:
        from lfd.datasets import load_recordings

        if self.folder is None:
            raise ValueError("dataset=recordings: name the folder, dataset.folder=<folder of .csv, .npz or .parquet>")
        return load_recordings(self.folder, **self.options)
