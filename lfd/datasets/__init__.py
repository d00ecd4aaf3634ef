"""Dataset loaders: LASA handwriting (offline), AutoLab co-manipulation (user-downloaded), synthetic ground truth.

Every loader returns :class:`~lfd.demos.DemoSet` objects (one per shape or symbol) whose ``meta`` says the source
and the unit. The dataset cards in ``datasets/*.md`` give sources, licences and layouts.

The LeRobot format, both ways, is :mod:`lfd.lerobot`. Deprecated here (for one release, with a
``DeprecationWarning``): ``lfd.datasets.export_lerobot``, ``barycenter_demo`` and ``load_lerobot``, and the modules
``lfd.datasets.lerobot_export`` and ``lfd.datasets.lerobot_import``.
"""

import importlib
import warnings

from lfd._lazy import lazy_exports

# each loader loads with its module (scipy.io, rosbags, pandas) on first use
_loader, __dir__, __all__ = lazy_exports(__name__, {
    "lfd.datasets.autolab": ["AUTOLAB_PERIOD", "DatasetNotFoundError", "load_autolab"],
    "lfd.datasets.lasa": ["lasa_shapes", "load_lasa"],
    "lfd.datasets.recordings": ["load_recordings"],
    "lfd.datasets.rosbag": ["BagError", "load_rosbag"],
    "lfd.datasets.synthetic": [
        "ORIENTATION_PATHS", "SYNTHETIC_PATHS", "make_comanipulation", "make_path_sets", "true_orientation",
    ],
})

#: Names that moved to lfd.lerobot.
_MOVED = ("barycenter_demo", "export_lerobot", "load_lerobot")


def __getattr__(name: str):
    if name in _MOVED:
        warnings.warn(f"lfd.datasets.{name} moved to lfd.lerobot.{name}; the old path goes in the next release",
                      DeprecationWarning, stacklevel=2)
        return getattr(importlib.import_module("lfd.lerobot"), name)
    return _loader(name)
