"""Metrics of an alignment: geometry (Hausdorff, DTW score) and synchrony (rho, entropy, snCSD, l2)."""

from lfd.metrics.geometry import dtw_score, hausdorff

__all__ = ["dtw_score", "hausdorff"]
