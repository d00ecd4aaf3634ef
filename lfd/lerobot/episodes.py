"""The episodes of an export and their one rate: what LeRobot's ``timestamp = frame_index / fps`` allows.

Every set's demos become episodes (a set's barycenter after them), in writing order, each named by where it comes
from for the messages. LeRobot stores one integer rate, so every episode must be sampled uniformly at it.
"""

from __future__ import annotations

import math
import warnings
from collections.abc import Iterable, Mapping, Sequence

import numpy as np

from lfd.demos import Demo, DemoError, DemoSet

__all__ = ["as_sets", "episode_fps", "episodes_of", "sampled_at"]

_RATE_TOLERANCE = 1e-3  # relative: a demo's mean rate must match fps this closely, and its steps be this even
_PYTHON_HINT = "re-time it (lfd.retime.retime_set) or resample it in time (lfd.retime.resample_at_rate)"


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


def sampled_at(demo: Demo, fps: int) -> bool:
    """Whether ``demo`` is sampled uniformly at ``fps`` (Hz)."""
    rate, even = _rate(demo)
    return even and abs(rate - fps) <= _RATE_TOLERANCE * fps


def episode_fps(episodes: Sequence[tuple[str, str, Demo]], fps: float | None, hint: str = _PYTHON_HINT) -> int:
    """The dataset's rate: ``fps`` checked against every episode, or inferred from the first one.

    ``hint`` says how to fix an episode at another rate (the Python functions, or the command's flags).
    """
    if fps is not None:
        fps = _check_fps(fps)
    for where, _, demo in episodes:
        rate, even = _rate(demo)
        if fps is None and even and rate >= 0.5:
            fps = int(round(rate))
        if fps is None or not sampled_at(demo, fps):
            wanted = f"fps={fps}" if fps is not None else "an integer fps"
            raise DemoError(
                f"{where}: sampled {'unevenly ' if not even else ''}at {rate:.6g} Hz; LeRobot needs every episode "
                f"at one uniform rate ({wanted}): {hint}"
            )
    return fps


def as_sets(sets: DemoSet | Iterable[DemoSet]) -> list[DemoSet]:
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


def episodes_of(sets: Sequence[DemoSet], barycenters: Mapping[str, Demo]) -> list[tuple[str, str, Demo]]:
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
