"""Metrics of an alignment: geometry (Hausdorff, DTW score) and synchrony (rho, entropy, snCSD, l2)."""

from lfd.metrics.geometry import dtw_score, hausdorff
from lfd.metrics.summary import alignment_metrics
from lfd.metrics.synchrony import entropy, l2, rho, sncsd, synchrony

__all__ = ["alignment_metrics", "dtw_score", "entropy", "hausdorff", "l2", "rho", "sncsd", "synchrony"]
