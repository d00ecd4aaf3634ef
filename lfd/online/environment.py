"""A LeRobot policy closed loop: :class:`PhasePolicy` feeds it the environment state computed at run time.

:class:`PhasePolicy` wraps a stock LeRobot policy (ACT, Diffusion) with its pre- and post-processors so that
``select_action(state)`` feeds it ``observation.state`` and the ``observation.environment_state`` that
:class:`lfd.lerobot.RuntimeEnvironmentState` computes from the robot's position (benchmarks/bench_policy_rollout.py).

Deprecated here, moved to :mod:`lfd.lerobot.environment` (this path re-exports them for one release, with a
``DeprecationWarning``): ``RuntimeEnvironmentState``, ``environment_state``, and ``ENVIRONMENT_KINDS`` (now
:data:`lfd.lerobot.ENVIRONMENT_STATES`).
"""

from __future__ import annotations

import importlib
import warnings

import numpy as np

__all__ = ["PhasePolicy"]

#: Names that moved: old name -> (module, name there).
_MOVED = {
    "RuntimeEnvironmentState": ("lfd.lerobot.environment", "RuntimeEnvironmentState"),
    "environment_state": ("lfd.lerobot.environment", "environment_state"),
    "ENVIRONMENT_KINDS": ("lfd.lerobot.features", "ENVIRONMENT_STATES"),
}


def __getattr__(name: str):
    if name not in _MOVED:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    module, new = _MOVED[name]
    warnings.warn(f"{__name__}.{name} moved to {module.rpartition('.')[0]}.{new}; the old path goes in the next "
                  "release", DeprecationWarning, stacklevel=2)
    return getattr(importlib.import_module(module), new)


class PhasePolicy:
    """A LeRobot policy fed the run-time environment state at every step.

    Parameters
    ----------
    policy : lerobot PreTrainedPolicy
        Trained on an export with ``observation.environment_state`` (ACT, Diffusion), in eval mode.
    environment : lfd.lerobot.RuntimeEnvironmentState
        Computes that state from the robot's position.
    preprocess, postprocess : callable
        The policy's processors (``lerobot.policies.factory.make_pre_post_processors``).
    fps : float
        The dataset's rate (the time between two steps, for ``kind="time"``).
    """

    def __init__(self, policy, environment, preprocess, postprocess, fps: float):
        self.policy, self.environment = policy, environment
        self.preprocess, self.postprocess, self.fps = preprocess, postprocess, float(fps)
        self.reset()

    def reset(self) -> None:
        """A new episode: the policy's action queue and the phase start again."""
        self.policy.reset()
        self.environment.reset()
        self.step = 0
        self.last_observation: dict | None = None

    def select_action(self, state) -> np.ndarray:
        """The action, shape (action_dim,), for the robot's ``state`` (n_dims,) (positions first)."""
        import torch

        state = np.asarray(state, dtype=np.float64)
        environment = self.environment(state[: self.environment.goal.shape[0]], self.step / self.fps)
        observation = {"observation.state": torch.tensor(state, dtype=torch.float32),
                       "observation.environment_state": torch.tensor(environment)}
        self.last_observation = observation
        with torch.no_grad():
            action = self.postprocess(self.policy.select_action(self.preprocess(observation)))
        self.step += 1
        return action.reshape(-1).cpu().numpy().astype(np.float64)
