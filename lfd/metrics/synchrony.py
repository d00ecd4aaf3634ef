"""Synchrony of aligned demonstrations with their barycenter: rho, symbolic entropy, snCSD (multiSyncPy), and l2.

SPEC §5: each demo (as :func:`lfd.metrics.alignment_metrics` chooses it: the demos on their own parameter, or the
method's aligned copies) is compared with the barycenter, one spatial dimension at a time as a two-signal group
(shape (2, n_points), multiSyncPy's (signals, time)), and the values are averaged over dimensions and demos. Two
series of different lengths are first resampled to the longer length by linear interpolation on the normalized
index. A dimension in which either signal is constant (AutoLab's z) has no phase or spectrum and is left out of the
three synchrony averages. ``l2`` is the cumulative error ``sum_t ||a_t - b_t||`` over all dimensions at once.

References
----------
Hudson, D., Wiltshire, T. J., & Atzmueller, M. (2023). multiSyncPy: A Python package for assessing multivariate
coordination dynamics. *Behavior Research Methods* 55, 932-962.
"""

from __future__ import annotations

import numpy as np
from multiSyncPy import synchrony_metrics
from scipy.signal import hilbert

__all__ = ["entropy", "equal_length", "l2", "rho", "sncsd", "stretch", "synchrony"]


def stretch(series: np.ndarray, n_points: int) -> np.ndarray:
    """A series resampled to ``n_points`` by linear interpolation on its normalized index.

    Parameters
    ----------
    series : array, shape (n_samples, n_dims)
    n_points : int

    Returns
    -------
    array, shape (n_points, n_dims)
        ``series`` itself when it already has ``n_points`` samples.
    """
    if len(series) == n_points:
        return series
    grid, knots = np.linspace(0.0, 1.0, n_points), np.linspace(0.0, 1.0, len(series))
    return np.stack([np.interp(grid, knots, column) for column in series.T], axis=1)


def equal_length(a: np.ndarray, b: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Both series at the longer one's length, by linear interpolation on the normalized index (:func:`stretch`).

    Parameters
    ----------
    a : array, shape (n_a, n_dims)
    b : array, shape (n_b, n_dims)

    Returns
    -------
    a, b : arrays, shape (max(n_a, n_b), n_dims)
    """
    a, b = np.asarray(a, dtype=np.float64), np.asarray(b, dtype=np.float64)
    if a.ndim == 1:
        a = a[:, None]
    if b.ndim == 1:
        b = b[:, None]
    if a.ndim != 2 or b.ndim != 2 or a.shape[1] != b.shape[1] or min(len(a), len(b)) < 2:
        raise ValueError(f"synchrony: expected two (n, n_dims) series with n >= 2, got {a.shape} and {b.shape}")
    n = max(len(a), len(b))
    return stretch(a, n), stretch(b, n)


def _per_dimension(a: np.ndarray, b: np.ndarray, metric) -> float:  # noqa: ANN001 - a function of (2, n) data
    a, b = equal_length(a, b)
    values = [
        metric(np.stack([a[:, dim], b[:, dim]]))
        for dim in range(a.shape[1])
        if np.ptp(a[:, dim]) > 0.0 and np.ptp(b[:, dim]) > 0.0
    ]
    return float(np.mean(values)) if values else float("nan")


def rho(a: np.ndarray, b: np.ndarray) -> float:
    """Cluster-phase synchrony rho (Richardson et al. 2012) of two series, averaged over dimensions.

    Phases are ``np.angle(scipy.signal.hilbert(signal))``; the value is multiSyncPy's group rho averaged over time,
    in [0, 1] (1: in phase throughout).

    Parameters
    ----------
    a, b : array, shape (n_points, n_dims)
    """
    return _per_dimension(a, b, lambda data: synchrony_metrics.rho(np.angle(hilbert(data, axis=1)))[1])


def entropy(a: np.ndarray, b: np.ndarray) -> float:
    """Symbolic entropy on terciles (Stevens & Galloway 2014), natural log, averaged over dimensions.

    Two signals give 9 possible patterns; ln 3 = 1.10 when they always sit in the same tercile (synchronized).

    Parameters
    ----------
    a, b : array, shape (n_points, n_dims)
    """
    return _per_dimension(a, b, synchrony_metrics.symbolic_entropy)


def sncsd(a: np.ndarray, b: np.ndarray) -> float:
    """Sum-normalized cross-spectral density (Hudson et al. 2023), averaged over dimensions; 1 for identical signals.

    Parameters
    ----------
    a, b : array, shape (n_points, n_dims)
    """
    return _per_dimension(a, b, lambda data: float(np.real(synchrony_metrics.sum_normalized_csd(data))))


def l2(a: np.ndarray, b: np.ndarray) -> float:
    """Cumulative l2 error ``sum_t ||a_t - b_t||`` (Euclidean norms over dimensions, summed, not averaged).

    Parameters
    ----------
    a, b : array, shape (n_points, n_dims)
    """
    a, b = equal_length(a, b)
    return float(np.linalg.norm(a - b, axis=1).sum())


def synchrony(aligned: np.ndarray, barycenter: np.ndarray) -> dict[str, float]:
    """rho, entropy, snCSD and l2 of every aligned demo against the barycenter, averaged over demos.

    Parameters
    ----------
    aligned : array, shape (n_demos, n_points, n_dims)
    barycenter : array, shape (n_points, n_dims)

    Returns
    -------
    dict
        ``{"rho", "entropy", "sncsd", "l2"}``, each the mean over demos (NaN-free demos and dimensions only for the
        first three).
    """
    out = {}
    for key, metric in (("rho", rho), ("entropy", entropy), ("sncsd", sncsd), ("l2", l2)):
        values = np.array([metric(demo, barycenter) for demo in aligned])
        out[key] = float(np.nanmean(values)) if np.isfinite(values).any() else float("nan")
    return out
