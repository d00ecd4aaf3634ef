"""Metrics of an alignment: geometry (Hausdorff, DTW score), synchrony (rho, entropy, snCSD, l2), orientation
(angular Hausdorff, DTW score under the pose distance)."""

from lfd._lazy import lazy_exports

# each metric loads with its module (scipy.spatial, multiSyncPy) on first use
__getattr__, __dir__, __all__ = lazy_exports(__name__, {
    "lfd.metrics.geometry": ["dtw_score", "hausdorff"],
    "lfd.metrics.orientation": ["angular_hausdorff", "orientation_metrics", "pose_dtw_score"],
    "lfd.metrics.summary": ["alignment_metrics"],
    "lfd.metrics.synchrony": ["entropy", "l2", "rho", "sncsd", "synchrony"],
})
