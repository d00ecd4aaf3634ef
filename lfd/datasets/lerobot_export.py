"""Deprecated: the LeRobot export moved to :mod:`lfd.lerobot` (``from lfd.lerobot import export_lerobot``).

This path re-exports its public names for one release and warns (``DeprecationWarning``) when imported:
:func:`~lfd.lerobot.export_lerobot`, :func:`~lfd.lerobot.barycenter_demo`, ``ACTIONS`` and ``ENVIRONMENT_STATES``
(:mod:`lfd.lerobot.export`), ``export_main``, ``LOADERS``, ``SOURCES`` and ``DEFAULT_BARYCENTER``
(:mod:`lfd.lerobot.command`, the ``lfd-export`` command).
"""

import warnings

from lfd.lerobot.command import DEFAULT_BARYCENTER, LOADERS, SOURCES, export_main
from lfd.lerobot.export import ACTIONS, ENVIRONMENT_STATES, barycenter_demo, export_lerobot

__all__ = ["ACTIONS", "DEFAULT_BARYCENTER", "ENVIRONMENT_STATES", "LOADERS", "SOURCES", "barycenter_demo",
           "export_lerobot", "export_main"]

warnings.warn("lfd.datasets.lerobot_export moved to lfd.lerobot (export_lerobot, barycenter_demo) and "
              "lfd.lerobot.command (export_main); the old path goes in the next release", DeprecationWarning,
              stacklevel=2)
