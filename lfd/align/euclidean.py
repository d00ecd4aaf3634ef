"""EUC: the pointwise mean of the demonstrations on a common grid.

Each demo is resampled to ``n_points`` uniform in its own normalized parameter (arc length after spatial sampling,
time otherwise); the barycenter is their mean, sample by sample: ``tslearn.barycenters.euclidean_barycenter`` of
those series (tested).

References
----------
Tavenard, R. et al. (2020). Tslearn, a machine learning toolkit for time series data. *JMLR* 21(118), 1-6.
"""

from __future__ import annotations

from lfd._arguments import count
from lfd.align._grid import common_grid
from lfd.align.base import Aligner, Alignment
from lfd.align.orientation import mean_path, on_common_grid
from lfd.demos import DemoSet

__all__ = ["Euclidean"]


class Euclidean(Aligner):
    """Euclidean barycenter: the mean of equal-length series, sample by sample.

    Parameters
    ----------
    n_points : int, optional
        Length of the common grid and of the barycenter; None keeps the longest demo's length.

    Notes
    -----
    ``aligned`` holds the resampled demos themselves: EUC aligns by the parameter alone. Pose demos: their
    orientations are slerped on the same grid and averaged per sample by the quaternion (eigenvector) mean
    (:mod:`lfd.align.orientation`), in ``barycenter_q`` and ``aligned_q``.
    """

    name = "euclidean"
    min_demos = 1
    orientation = True

    def __init__(self, n_points: int | None = None) -> None:
        self.n_points = None if n_points is None else count("n_points", n_points, 2)

    def _fit(self, demos: DemoSet) -> Alignment:
        series = common_grid(demos, self.n_points)
        q = on_common_grid(demos, series.shape[1])
        return Alignment(barycenter=series.mean(axis=0), aligned=series, method=self.name,
                         barycenter_q=None if q is None else mean_path(q), aligned_q=q)
