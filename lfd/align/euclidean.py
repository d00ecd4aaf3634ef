"""EUC: the pointwise mean of the demonstrations on a common grid.

Each demo is resampled to ``n_points`` uniform in its own normalized parameter (arc length after spatial sampling,
time otherwise); the barycenter is ``tslearn.barycenters.euclidean_barycenter`` of those series.

References
----------
Tavenard, R. et al. (2020). Tslearn, a machine learning toolkit for time series data. *JMLR* 21(118), 1-6.
"""

from __future__ import annotations

from tslearn.barycenters import euclidean_barycenter

from lfd.align._grid import common_grid
from lfd.align.base import Aligner, Alignment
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
    ``aligned`` holds the resampled demos themselves: EUC aligns by the parameter alone.
    """

    name = "euclidean"
    min_demos = 1

    def __init__(self, n_points: int | None = None) -> None:
        self.n_points = n_points

    def _fit(self, demos: DemoSet) -> Alignment:
        series = common_grid(demos, self.n_points)
        return Alignment(barycenter=euclidean_barycenter(series), aligned=series, method=self.name)
