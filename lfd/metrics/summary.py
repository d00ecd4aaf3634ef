"""All the metrics of one alignment as a flat dict: synchrony (SPEC §5) and geometry (paper Sec. IV-C).

Which series the synchrony metrics compare with the barycenter (``against``):

- ``"demos"`` (default, the reading that fits the paper's Table II): each demonstration in its own domain, i.e. on
  its normalized time, or on its normalized arc length after spatial sampling, resampled to ``n_points`` (1000, the
  LASA recording length; the paper: "trajectories have been resampled in this section"), against the barycenter
  resampled to the same length. Evidence: the paper gives EUC, DTWGI and DTAN almost the same l2 (92.25, 92.17,
  92.25 in time; 66.97, 67.63, 66.97 in arc length) and DBA a worse one (105.3, 69.1); had the methods' DTW-warped
  copies been compared, DBA and DTWGI would score far below EUC (their copies are warped onto the barycenter: l2
  3.7 against EUC's 22.9 on the same runs). And l2 ~ 92 for unit-box LASA shapes is about 0.09 per point over 1000
  points. So the metrics measure how well one barycenter represents the demonstrations as they are in each domain.
- ``"aligned"``: the method's own aligned copies (``Alignment.aligned``), e.g. DBA's demos carried along their DTW
  paths: how well the method warped them.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING

import numpy as np

from lfd.demos import DemoError, DemoSet
from lfd.metrics.geometry import dtw_score, hausdorff
from lfd.metrics.synchrony import stretch, synchrony

if TYPE_CHECKING:
    from lfd.align.base import Alignment

__all__ = ["AGAINST", "alignment_metrics"]

#: What the synchrony metrics compare with the barycenter.
AGAINST = ("demos", "aligned")


def alignment_metrics(
    alignment: Alignment,
    demos: DemoSet,
    truth: np.ndarray | None = None,
    against: str = "demos",
    n_points: int | None = 1000,
    references: Mapping[str, DemoSet] | None = None,
    per_demo: bool = False,
) -> dict[str, float | np.ndarray]:
    """Every metric of an alignment.

    Parameters
    ----------
    alignment : Alignment
        An aligner's output on ``demos``.
    demos : DemoSet
        The demonstrations exactly as they were given to the aligner (raw, or after spatial sampling).
    truth : array, shape (n_points, n_dims), optional
        The true path; defaults to ``demos.truth``.
    against : {"demos", "aligned"}
        What the synchrony metrics compare with the barycenter (module docstring): ``"demos"``, each demo on its own
        normalized parameter (arc length when the demos carry ``s``, else time; ``lfd.align._grid.common_grid``),
        or ``"aligned"``, the method's aligned copies (on their normalized index).
    n_points : int, optional
        Both the compared series and the barycenter are resampled to this length first (1000: the paper's T2 scale);
        None keeps the series' length (the longest demo's with ``"demos"``) and stretches the shorter of each pair.
    references : mapping of str -> DemoSet, optional
        Named sets the barycenter is also scored against, the same for every pipeline (e.g. ``"recordings"``: the
        raw recordings; ``"ss"``: their spatial samples): adds ``hausdorff_<name>``, ``dtw_<name>`` (root form,
        ``tslearn.metrics.dtw``, the paper's magnitudes) and ``dtw_squared_<name>`` (the metrics note's eq. 12).
    per_demo : bool
        Return the per-demo metrics as arrays of shape (n_demos,) (one value per demonstration or reference demo)
        instead of their means; the truth metrics stay floats.

    Returns
    -------
    dict
        - ``rho``, ``entropy``, ``sncsd``, ``l2``: each compared series against the barycenter, per dimension,
          averaged over dimensions (and over demos unless ``per_demo``; :func:`lfd.metrics.synchrony.synchrony`).
        - ``hausdorff``, ``dtw``: the barycenter against each demonstration as given to the aligner (its own
          samples, not resampled; ``dtw`` squared), averaged over demos. So d_DTW grows with the demos' number of
          samples, as the paper notes for small SS steps.
        - ``hausdorff_<name>``, ``dtw_<name>``, ``dtw_squared_<name>`` for each of ``references``.
        - ``truth_hausdorff``, ``truth_dtw`` (squared), and with ``references`` also ``hausdorff_truth``,
          ``dtw_truth`` (root), ``dtw_squared_truth``: the barycenter against the true path, when one is known.
    """
    from lfd.align._grid import common_grid  # lfd.align imports the aligners (and torch): only when measuring

    if against not in AGAINST:
        raise ValueError(f"metrics: against must be one of {AGAINST}, got {against!r}")
    if len(alignment.aligned) != len(demos):
        raise DemoError(
            f"metrics: the alignment has {len(alignment.aligned)} aligned demos but set '{demos.name}' has {len(demos)}"
        )
    barycenter = np.asarray(alignment.barycenter, dtype=np.float64)
    if against == "demos":
        series = common_grid(demos, n_points)
    else:
        series = np.asarray(alignment.aligned, dtype=np.float64)
        series = series if n_points is None else np.stack([stretch(copy, n_points) for copy in series])
    compared = barycenter if n_points is None else stretch(barycenter, n_points)
    out: dict = synchrony(series, compared, per_demo=per_demo)  # per demo: the values synchrony() averages
    reduce = np.asarray if per_demo else (lambda values: float(np.mean(values)))
    squared = [dtw_score(barycenter, demo.x) for demo in demos]
    out["hausdorff"] = reduce([hausdorff(barycenter, demo.x) for demo in demos])
    out["dtw"] = reduce(squared)
    for name, reference in dict(references or {}).items():
        squared = np.array([dtw_score(barycenter, demo.x) for demo in reference])
        out[f"hausdorff_{name}"] = reduce([hausdorff(barycenter, demo.x) for demo in reference])
        out[f"dtw_{name}"] = reduce(np.sqrt(squared))
        out[f"dtw_squared_{name}"] = reduce(squared)
    truth = demos.truth if truth is None else truth
    if truth is not None:
        out["truth_hausdorff"] = hausdorff(barycenter, truth)
        out["truth_dtw"] = dtw_score(barycenter, truth)
        if references:
            out["hausdorff_truth"] = out["truth_hausdorff"]
            out["dtw_truth"] = float(np.sqrt(out["truth_dtw"]))
            out["dtw_squared_truth"] = out["truth_dtw"]
    return out
