"""The LeRobot v3.0 dataset format, both ways: export demonstrations, load episodes, and the run-time state.

- :mod:`lfd.lerobot.export`: :func:`export_lerobot` writes sets of demonstrations as a dataset (one episode per demo,
  the set's name as the task), :func:`barycenter_demo` times a set's barycenter as an episode of its own. It is
  built from :mod:`~lfd.lerobot.episodes` (the episodes and their one rate), :mod:`~lfd.lerobot.features` (lerobot's
  feature dictionary), :mod:`~lfd.lerobot.frames` (the columns, through lerobot's writer), :mod:`~lfd.lerobot.stats`
  (exact ``meta/stats.json``) and :mod:`~lfd.lerobot.safe_write` (lock, partial folder, safe overwrite).
- :mod:`lfd.lerobot.load`: :func:`load_lerobot` reads a dataset's episodes back as :class:`~lfd.demos.DemoSet`
  objects grouped by task.
- :mod:`lfd.lerobot.environment`: :func:`environment_state`, the exported ``observation.environment_state``, and
  :class:`RuntimeEnvironmentState`, the same computed from the robot's position at run time.
- :mod:`lfd.lerobot.command`: the ``lfd-export`` command.

lerobot itself loads when a dataset is first written or read, not with ``import lfd.lerobot``.
"""

from lfd._lazy import lazy_exports

__getattr__, __dir__, __all__ = lazy_exports(__name__, {
    "lfd.lerobot.environment": ["RuntimeEnvironmentState", "environment_state"],
    "lfd.lerobot.export": ["barycenter_demo", "export_lerobot"],
    "lfd.lerobot.features": ["ACTIONS", "ENVIRONMENT_STATES", "QUATERNION_NAMES"],
    "lfd.lerobot.load": ["load_lerobot", "split_pose"],
})
