"""Dataset loaders: LASA handwriting (offline), AutoLab co-manipulation (user-downloaded), synthetic ground truth.

Every loader returns :class:`~lfd.demos.DemoSet` objects (one per shape or symbol) whose ``meta`` says the source
and the unit. The dataset cards in ``datasets/*.md`` give sources, licences and layouts.
"""

from lfd.datasets.autolab import AUTOLAB_PERIOD, DatasetNotFoundError, load_autolab
from lfd.datasets.lasa import lasa_shapes, load_lasa
from lfd.datasets.synthetic import SYNTHETIC_PATHS, make_comanipulation

__all__ = [
    "AUTOLAB_PERIOD",
    "SYNTHETIC_PATHS",
    "DatasetNotFoundError",
    "lasa_shapes",
    "load_autolab",
    "load_lasa",
    "make_comanipulation",
]
