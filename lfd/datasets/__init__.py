"""Dataset loaders: LASA handwriting (offline), AutoLab co-manipulation (user-downloaded), synthetic ground truth.

Every loader returns :class:`~lfd.demos.DemoSet` objects (one per shape or symbol) whose ``meta`` says the source
and the unit. The dataset cards in ``datasets/*.md`` give sources, licences and layouts.
"""

from lfd._lazy import lazy_exports

# each loader loads with its module (scipy.io, rosbags, lerobot, pandas) on first use
__getattr__, __dir__, __all__ = lazy_exports(__name__, {
    "lfd.datasets.autolab": ["AUTOLAB_PERIOD", "DatasetNotFoundError", "load_autolab"],
    "lfd.datasets.lasa": ["lasa_shapes", "load_lasa"],
    "lfd.datasets.lerobot_export": ["barycenter_demo", "export_lerobot"],
    "lfd.datasets.lerobot_import": ["load_lerobot"],
    "lfd.datasets.recordings": ["load_recordings"],
    "lfd.datasets.rosbag": ["BagError", "load_rosbag"],
    "lfd.datasets.synthetic": [
        "ORIENTATION_PATHS", "SYNTHETIC_PATHS", "make_comanipulation", "make_path_sets", "true_orientation",
    ],
})
