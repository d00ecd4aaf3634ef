"""Deprecated: the LeRobot import moved to :mod:`lfd.lerobot` (``from lfd.lerobot import load_lerobot``).

This path re-exports its public names for one release and warns (``DeprecationWarning``) when imported:
:func:`~lfd.lerobot.load_lerobot`, :func:`~lfd.lerobot.split_pose` and ``QUATERNION_NAMES``.
"""

import warnings

from lfd.lerobot.features import QUATERNION_NAMES
from lfd.lerobot.load import load_lerobot, split_pose

__all__ = ["QUATERNION_NAMES", "load_lerobot", "split_pose"]

warnings.warn("lfd.datasets.lerobot_import moved to lfd.lerobot (load_lerobot, split_pose, QUATERNION_NAMES); the "
              "old path goes in the next release", DeprecationWarning, stacklevel=2)
