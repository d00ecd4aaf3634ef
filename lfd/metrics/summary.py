"""All the metrics of one alignment as a flat dict: synchrony (SPEC §5) and geometry (paper Sec. IV-C)."""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from lfd.demos import DemoError, DemoSet
from lfd.metrics.geometry import dtw_score, hausdorff
from lfd.metrics.synchrony import synchrony

if TYPE_CHECKING:
    from lfd.align.base import Alignment

__all__ = ["alignment_metrics"]


def alignment_metrics(alignment: Alignment, demos: DemoSet, truth: np.ndarray | None = None) -> dict[str, float]:
    """Every metric of an alignment.

    Parameters
    ----------
    alignment : Alignment
        An aligner's output on ``demos``.
    demos : DemoSet
        The demonstrations exactly as they were given to the aligner (raw, or after spatial sampling).
    truth : array, shape (n_points, n_dims), optional
        The true path; defaults to ``demos.truth``.

    Returns
    -------
    dict of float
        - ``rho``, ``entropy``, ``sncsd``, ``l2``: each aligned demo against the barycenter, per dimension, averaged
          (:func:`lfd.metrics.synchrony.synchrony`).
        - ``hausdorff``, ``dtw``: the paper's T3 d_H and d_DTW, which take "as a ground truth the computed
          barycenter": the barycenter against each demonstration as given to the aligner (its own samples, not the
          aligned copy), averaged over demos. So d_DTW grows with the demos' number of samples, as the paper notes
          for small SS steps.
        - ``truth_hausdorff``, ``truth_dtw``: the barycenter against the true path, when one is known.
    """
    if len(alignment.aligned) != len(demos):
        raise DemoError(
            f"metrics: the alignment has {len(alignment.aligned)} aligned demos but set '{demos.name}' has {len(demos)}"
        )
    barycenter = alignment.barycenter
    out = synchrony(alignment.aligned, barycenter)
    out["hausdorff"] = float(np.mean([hausdorff(barycenter, demo.x) for demo in demos]))
    out["dtw"] = float(np.mean([dtw_score(barycenter, demo.x) for demo in demos]))
    truth = demos.truth if truth is None else truth
    if truth is not None:
        out["truth_hausdorff"] = hausdorff(barycenter, truth)
        out["truth_dtw"] = dtw_score(barycenter, truth)
    return out
