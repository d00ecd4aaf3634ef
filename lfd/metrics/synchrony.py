"""Synchrony of aligned demonstrations with their barycenter: rho, symbolic entropy, snCSD (multiSyncPy), and l2.

SPEC §5: each demo (as :func:`lfd.metrics.alignment_metrics` chooses it: the demos on their own parameter, or the
method's aligned copies) is compared with the barycenter, one spatial dimension at a time as a two-signal group
(shape (2, n_points), multiSyncPy's (signals, time)), and the values are averaged over dimensions and demos. Two
series of different lengths are first resampled to the longer length by linear interpolation on the normalized
index. A dimension in which either signal is constant (AutoLab's z) has no phase or spectrum and is left out of the
three synchrony averages. ``l2`` is the cumulative error ``sum_t ||a_t - b_t||`` over all dimensions at once.

rho, symbolic entropy and snCSD are multiSyncPy's definitions computed for all (demo, dimension) pairs at once (its
functions take one pair a call, and entropy loops in Python over the time steps: 0.5 s per LASA group at 1000
points); the tests hold them equal to direct multiSyncPy calls.

References
----------
Hudson, D., Wiltshire, T. J., & Atzmueller, M. (2023). multiSyncPy: A Python package for assessing multivariate
coordination dynamics. *Behavior Research Methods* 55, 932-962.
"""

from __future__ import annotations

import numpy as np

from lfd.metrics._spectral import csd, hilbert  # scipy.signal's, on NumPy's FFT: no 1 s import in every process

# multiSyncPy, which imports seaborn and pyplot, is not needed: its definitions are computed here.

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


def _pairs(series: np.ndarray, barycenter: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Every (demo, dimension) pair as two signals of equal length, and which pairs vary.

    Parameters
    ----------
    series : array, shape (n_demos, n_a, n_dims)
    barycenter : array, shape (n_b, n_dims)

    Returns
    -------
    x, y : arrays, shape (n_demos, n_dims, n)
        Demo and barycenter signals, both at ``n = max(n_a, n_b)`` (:func:`equal_length`).
    varies : array of bool, shape (n_demos, n_dims)
        Neither signal is constant (a constant one has no phase or spectrum).
    """
    pairs = [equal_length(demo, barycenter) for demo in series]
    x = np.stack([a.T for a, _ in pairs])
    y = np.stack([b.T for _, b in pairs])
    return x, y, (np.ptp(x, axis=2) > 0.0) & (np.ptp(y, axis=2) > 0.0)


def _rho(x: np.ndarray, y: np.ndarray) -> np.ndarray:
    """``multiSyncPy.synchrony_metrics.rho`` of each pair (2, n), batched; shape (n_demos, n_dims).

    As there, with phases from the analytic signal: the group's mean phase ``q`` at each step, each signal's phase
    relative to it and that relative phase's circular mean ``phi_bar``, then ``|mean over the two signals of
    exp(i (phi - phi_bar))|`` averaged over time. The same operations in the same order, over all pairs at once.
    """
    phases = np.angle(hilbert(np.stack([x, y], axis=2)))  # (D, d, 2, n)
    q_dash = np.exp(phases * 1j).mean(axis=-2)  # (D, d, n)
    phi = phases - np.arctan2(q_dash.imag, q_dash.real)[..., None, :]
    phi_bar_dash = np.exp(phi * 1j).mean(axis=-1)  # (D, d, 2)
    phi_bar = np.arctan2(phi_bar_dash.imag, phi_bar_dash.real)
    return np.abs(np.exp((phi - phi_bar[..., None]) * 1j).mean(axis=-2)).mean(axis=-1)


def _entropy(x: np.ndarray, y: np.ndarray) -> np.ndarray:
    """``multiSyncPy.synchrony_metrics.symbolic_entropy`` of each pair, batched; shape (n_demos, n_dims).

    As there: each signal mapped to its terciles (0 below the first, 1 below the second, else 2), the pair's
    symbols form one of 9 patterns per time step, and the value is the Shannon entropy (nats) of the patterns.
    """

    def terciles(signal: np.ndarray) -> np.ndarray:
        low, high = np.quantile(signal, [1 / 3, 2 / 3], axis=-1)
        return np.where(signal < low[..., None], 0, np.where(signal < high[..., None], 1, 2))

    patterns = 3 * terciles(x) + terciles(y)  # (D, d, n), in 0..8
    counts = (patterns[..., None] == np.arange(9)).sum(axis=2)  # (D, d, 9)
    p = counts / patterns.shape[-1]
    with np.errstate(divide="ignore", invalid="ignore"):
        terms = np.where(counts > 0, p * np.log(p), 0.0)
    return -terms.sum(axis=-1)


def _sncsd(x: np.ndarray, y: np.ndarray) -> np.ndarray:
    """``multiSyncPy.synchrony_metrics.sum_normalized_csd`` of each pair, batched; shape (n_demos, n_dims).

    As there: ``sum |P_xy|^2 / sum P_xx P_yy`` with ``scipy.signal.csd``, ``nperseg = n // 4`` below 1024 samples
    (scipy's default above).
    """
    n = x.shape[-1]
    nperseg = n // 4 if n // 256 < 4 else 256
    with np.errstate(divide="ignore", invalid="ignore"):
        p_xy = csd(x, y, nperseg)
        p_xx, p_yy = csd(x, x, nperseg), csd(y, y, nperseg)
        return np.real((np.abs(p_xy) ** 2).sum(axis=-1) / (p_xx * p_yy).sum(axis=-1))


def _per_demo(values: np.ndarray, varies: np.ndarray) -> np.ndarray:
    """Mean over the dimensions that vary, per demo (NaN where none does); shape (n_demos,)."""
    with np.errstate(invalid="ignore"):
        return np.where(varies, values, 0.0).sum(axis=1) / varies.sum(axis=1)


def _pairwise(a: np.ndarray, b: np.ndarray, kernel) -> float:  # noqa: ANN001 - one of the kernels above
    x, y, varies = _pairs(np.asarray(a, dtype=np.float64)[None], b)
    return float(_per_demo(kernel(x, y), varies)[0])


def rho(a: np.ndarray, b: np.ndarray) -> float:
    """Cluster-phase synchrony rho (Richardson et al. 2012) of two series, averaged over dimensions.

    Phases are ``np.angle(scipy.signal.hilbert(signal))``; the value is multiSyncPy's group rho averaged over time,
    in [0, 1] (1: in phase throughout).

    Parameters
    ----------
    a, b : array, shape (n_points, n_dims)
    """
    return _pairwise(a, b, _rho)


def entropy(a: np.ndarray, b: np.ndarray) -> float:
    """Symbolic entropy on terciles (Stevens & Galloway 2014), natural log, averaged over dimensions.

    Two signals give 9 possible patterns; ln 3 = 1.10 when they always sit in the same tercile (synchronized).

    Parameters
    ----------
    a, b : array, shape (n_points, n_dims)
    """
    return _pairwise(a, b, _entropy)


def sncsd(a: np.ndarray, b: np.ndarray) -> float:
    """Sum-normalized cross-spectral density (Hudson et al. 2023), averaged over dimensions; 1 for identical signals.

    Parameters
    ----------
    a, b : array, shape (n_points, n_dims)
    """
    return _pairwise(a, b, _sncsd)


def l2(a: np.ndarray, b: np.ndarray) -> float:
    """Cumulative l2 error ``sum_t ||a_t - b_t||`` (Euclidean norms over dimensions, summed, not averaged).

    Parameters
    ----------
    a, b : array, shape (n_points, n_dims)
    """
    a, b = equal_length(a, b)
    return float(np.linalg.norm(a - b, axis=1).sum())


def synchrony(aligned: np.ndarray, barycenter: np.ndarray, per_demo: bool = False) -> dict:
    """rho, entropy, snCSD and l2 of every demo against the barycenter, averaged over demos (one batched pass).

    Parameters
    ----------
    aligned : array, shape (n_demos, n_points, n_dims)
        The series compared with the barycenter (see :func:`lfd.metrics.alignment_metrics`).
    barycenter : array, shape (n_points, n_dims)
    per_demo : bool
        Return each demo's own values, arrays of shape (n_demos,) (NaN where a demo has no finite value), instead of
        their means; the same values as this function on each demo alone.

    Returns
    -------
    dict
        ``{"rho", "entropy", "sncsd", "l2"}``, each the mean over demos (NaN-free demos and dimensions only for the
        first three), or with ``per_demo`` each demo's value.
    """
    x, y, varies = _pairs(np.asarray(aligned, dtype=np.float64), barycenter)
    out = {}
    for key, kernel in (("rho", _rho), ("entropy", _entropy), ("sncsd", _sncsd)):
        values = _per_demo(kernel(x, y), varies)
        if per_demo:
            out[key] = np.where(np.isfinite(values), values, np.nan)
        else:
            out[key] = float(np.nanmean(values)) if np.isfinite(values).any() else float("nan")
    l2_values = np.linalg.norm(x - y, axis=1).sum(axis=1)
    out["l2"] = l2_values if per_demo else float(np.mean(l2_values))
    return out
