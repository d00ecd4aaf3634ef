"""Write demonstrations as a LeRobot v3.0 dataset, through lerobot's own writer.

One episode per demonstration, ``task`` = the set's name (LASA shape, AutoLab symbol); an optional barycenter per
set becomes its own episode with task ``"<name>/barycenter"``. Features:

- ``observation.state`` float32 (d,): the positions; for pose demos (with ``q``) float32 (d + 4,), the positions
  and the quaternion, its dimensions named ``..., qx, qy, qz, qw`` (:data:`lfd.lerobot.QUATERNION_NAMES`), which
  :func:`lfd.lerobot.load_lerobot` reads back as ``.x`` and ``.q``; the action is then of that state too.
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
by :func:`lfd.lerobot.load_lerobot` carries them in its ``meta``, so its re-export has the original's. After
``finalize()``, ``meta/stats.json`` is rewritten with exact statistics over all frames (min, max, mean, std, count and
lerobot's quantiles q01 ... q99), where lerobot itself averages per-episode quantiles (:mod:`lfd.lerobot.stats`).

LeRobot stores one integer rate and writes ``timestamp = frame_index / fps``: every episode must be sampled uniformly
at that rate. Raw AutoLab (1 kHz) and synthetic data are; LASA (each demo its own non-integer rate) and spatially
sampled data are not, so re-time them first (:func:`lfd.retime.retime_set`) or resample them in time
(:func:`lfd.retime.resample_at_rate`).

Safe writing (:mod:`lfd.lerobot.safe_write`): the export writes into a hidden sibling folder
``.<target>.lfd-partial-*`` and renames it into place once ``finalize()`` has run; a failure or an interrupt removes
that folder. ``overwrite=True`` replaces only a LeRobot
dataset (a folder holding ``meta/info.json``) or an empty folder, anything else is refused and nothing is deleted,
and the old dataset is replaced only by a complete one. A lock file ``.<target>.lfd-lock`` holding the writer's PID
and start time (:mod:`lfd.lock`) refuses a second export to the same target while one runs. A process killed outright
(SIGKILL) may leave a partial folder and its lock behind, never a partial target: the next export to that target
(also one that is then refused) removes them, and puts back a previous dataset that the kill left inside it (a kill
between the two renames of an overwrite).
"""

from __future__ import annotations

import logging
import os
from collections.abc import Callable, Iterable, Mapping, Sequence
from pathlib import Path

import numpy as np

from lfd.demos import Demo, DemoSet
from lfd.lerobot.episodes import as_sets, episode_fps, episodes_of
from lfd.lerobot.features import ACTION, ACTIONS, ENVIRONMENT_STATES, feature_dictionary, shared
from lfd.lerobot.frames import write_dataset
from lfd.lerobot.safe_write import recover, replaceable, staged

__all__ = ["ACTIONS", "ENVIRONMENT_STATES", "barycenter_demo", "export_lerobot"]

log = logging.getLogger(__name__)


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
        wrote and :func:`~lfd.lerobot.load_lerobot` read), else ``"position"``.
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
        the sets' ``meta["names"]`` (a dataset read by :func:`~lfd.lerobot.load_lerobot`), else x, y, z (x0, x1, ...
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
    sets = as_sets(sets)
    if action is None:
        action = (shared(sets, "modes") or {}).get(ACTION) or "position"
    if action not in ACTIONS:
        raise ValueError(f"export_lerobot: action must be one of {ACTIONS}, got {action!r}")
    if environment_state is not None and environment_state not in ENVIRONMENT_STATES:
        raise ValueError(f"export_lerobot: environment_state must be one of {ENVIRONMENT_STATES} or None, got "
                         f"{environment_state!r}")
    robot_type = shared(sets, "robot_type") if robot_type is None else robot_type
    if robot_type is not None and not isinstance(robot_type, str):
        raise TypeError(f"export_lerobot: robot_type must be a string, got {type(robot_type).__name__} "
                        f"{robot_type!r}")
    if names is not None and not isinstance(names, Mapping):
        raise TypeError(f"export_lerobot: names must map feature keys to lists of names, e.g. "
                        f"{{'observation.state': ['x', 'y']}}, got {names!r}")
    episodes = episodes_of(sets, dict(barycenters or {}))
    fps = episode_fps(episodes, fps)
    features = feature_dictionary(sets, episodes, action, environment_state, dict(names or {}))

    target = Path(target).absolute()
    recover(target)
    replaceable(target, overwrite)
    try:
        target.parent.mkdir(parents=True, exist_ok=True)
    except OSError as error:
        raise OSError(f"export_lerobot: cannot write to {target}: {error}") from error
    with staged(target, overwrite) as root:
        write_dataset(root, repo_id or f"lfd/{target.name}", fps, features, robot_type, episodes, action,
                      environment_state, progress)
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
