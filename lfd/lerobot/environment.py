"""``observation.environment_state``: what the export writes, and the same computed from the robot's state at run time.

A LeRobot policy trained on an :func:`lfd.lerobot.export_lerobot` dataset with ``environment_state=`` reads, at
every step, ``(phase, distance to the goal)``. The export computes it from each episode's own arc length (or time)
and last position; at run time the robot has no arc length, so :class:`RuntimeEnvironmentState` estimates it along
the skill (the barycenter, :class:`lfd.online.phase.PhaseEstimator`) and takes the skill's last point as the goal.
Both go through :func:`environment_state`, the one place the two values are computed; replaying an exported episode
against itself gives the exported column bit for bit (tests/test_online_environment.py). A policy fed this state
closes the loop in :class:`lfd.online.environment.PhasePolicy`.
"""

from __future__ import annotations

import numpy as np

from lfd.demos import Demo, DemoError
from lfd.lerobot.features import ENVIRONMENT_STATES
from lfd.online.phase import PhaseEstimator

__all__ = ["RuntimeEnvironmentState", "environment_state"]


def environment_state(progress, total: float, x, goal) -> np.ndarray:
    """``(progress / total, |goal - x|)`` per row: the environment state of the export and of the run time.

    Parameters
    ----------
    progress : array, shape (n,)
        Arc length (or time) since the start, in the unit of ``total``.
    total : float
        The whole skill's arc length (or duration); 0 gives a phase of 0.
    x : array, shape (n, n_dims)
        Positions.
    goal : array, shape (n_dims,)
        The goal (the skill's last position).

    Returns
    -------
    array, shape (n, 2), float64
    """
    progress = np.asarray(progress, dtype=np.float64)
    phase = progress / total if total > 0 else np.zeros_like(progress)
    return np.column_stack([phase, np.linalg.norm(goal - x, axis=1)])


class RuntimeEnvironmentState:
    """The environment state of a skill, one robot state at a time.

    Parameters
    ----------
    skill : Demo
        The skill the policy was trained to reproduce: its positions ``x`` (M, d), with ``s`` (M,) for
        ``kind="arc_length"`` (default: the cumulative chord lengths) and ``t`` for ``kind="time"``; the goal is
        its last position.
    kind : {"arc_length", "time"}
        The phase variable the dataset was exported with (:data:`lfd.lerobot.ENVIRONMENT_STATES`).
    window, monotone
        Of the phase estimator (:class:`~lfd.online.phase.PhaseEstimator`).
    """

    def __init__(self, skill: Demo, kind: str = "arc_length", window: float = 0.1, monotone: bool = False):
        if kind not in ENVIRONMENT_STATES:
            raise ValueError(f"RuntimeEnvironmentState: kind must be one of {ENVIRONMENT_STATES}, got {kind!r}")
        self.kind, self.skill = kind, skill
        self.goal = np.asarray(skill.x[-1], dtype=np.float64)
        self.estimator = PhaseEstimator(skill.x, skill.s, window=window, monotone=monotone, label=skill.label)
        self.total = self.estimator.length if kind == "arc_length" else float(skill.t[-1] - skill.t[0])

    def reset(self) -> None:
        """A new episode: the phase starts again."""
        self.estimator.reset()

    def __call__(self, x, elapsed: float | None = None) -> np.ndarray:
        """The state for the robot at position ``x`` (n_dims,) after ``elapsed`` seconds of the episode (needed by
        ``kind="time"``, clipped to the skill's duration).

        Returns
        -------
        array, shape (2,), float32
            ``(phase, distance to the goal)``, as the dataset stores it.
        """
        x = np.asarray(x, dtype=np.float64)
        if self.kind == "arc_length":
            progress = self.estimator.update(x) - self.estimator.s[0]
        else:
            if elapsed is None:
                raise DemoError(f"skill '{self.skill.label}': a time phase needs the elapsed time of the episode")
            self.estimator.update(x)  # checks the position like the arc-length case
            progress = min(max(float(elapsed), 0.0), self.total)
        return environment_state(np.array([progress]), self.total, x[None], self.goal)[0].astype(np.float32)
