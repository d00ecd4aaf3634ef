"""scikit-learn's Gaussian mixtures with full covariances, fitted by lfd's compiled EM.

:func:`fit_mixture` with ``bayesian=True`` is ``sklearn.mixture.BayesianGaussianMixture(n_components,
weight_concentration_prior=..., max_iter=..., covariance_type="full", init_params="kmeans",
random_state=...).fit(X)``: Dirichlet-process weights, the priors scikit-learn takes from the data (mean prior the
rows' mean, mean precision 1, degrees of freedom ``n_features``, covariance prior ``np.cov(X.T)``), tol 1e-3,
reg_covar 1e-6, one initialisation. With ``bayesian=False`` it is ``GaussianMixture`` with the same settings. Both
start from scikit-learn's own ``KMeans`` labels (the same ``random_state`` handling), run the same variational (or
plain) EM, stop on the same test (``abs(change of the lower bound) < tol``, the lower bound computed as
scikit-learn's) and warn with the same ``ConvergenceWarning`` when ``max_iter`` ends the loop.

What is compiled is the work on every row, each iteration: the E-step's log densities, log-sum-exp and
responsibilities (:func:`_e_step`), and the M-step's sums over rows (:func:`_moments`, :func:`_scatter`), in kernels
cached on disk (:mod:`lfd._cache`). The per-component algebra (the priors' updates, digamma, the Cholesky factors
of the precisions, the lower bound) is numpy and scipy in scikit-learn's own order of operations, on a few numbers.
Every row-wise expression mirrors scikit-learn's (``X @ P - mu @ P``, then the squared norm; numpy's pairwise order
of the short sums over components; the log-sum-exp of ``sklearn.utils._array_api._logsumexp``). Where scikit-learn
calls BLAS (``X @ P``, ``resp.T @ X``, the scatter matrices) the kernels sum in their own order (interleaved
running sums, which vectorize), the scatter matrices are computed on their upper triangle and mirrored, and a
responsibility is ``exp(w - max) / (m (1 + s))`` rather than a second ``exp``: the last digits differ. The fitted
weights, means, covariances and the lower bound equal scikit-learn's to 1e-10 relative (about 1e-12 on the paper's
rows), the iteration count and convergence exactly (tests/test_mixture_parity.py). scikit-learn's last E-step
after the loop is left out: it only makes ``fit_predict``'s labels, which lfd does not read. KMeans and the small
solves run on one thread (their OpenMP and BLAS threads only wait for each other on a busy machine; the labels are
the same).

Other options (covariance types other than "full", other initialisations) fit scikit-learn's estimators
themselves: the one rule is :func:`covers`.

References
----------
Bishop, C. M. (2006). *Pattern Recognition and Machine Learning*, Sec. 10.2 (variational Gaussian mixture) and
Blei, D. M., & Jordan, M. I. (2006). Variational inference for Dirichlet process mixtures. *Bayesian Analysis* 1(1).
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass

import numba
import numpy as np
from scipy.linalg import cholesky, solve_triangular
from scipy.special import betaln, digamma, gammaln
from sklearn.cluster import KMeans
from sklearn.exceptions import ConvergenceWarning
from sklearn.mixture import BayesianGaussianMixture, GaussianMixture
from sklearn.utils import check_random_state
from threadpoolctl import threadpool_limits

__all__ = ["Mixture", "covers", "fit_mixture"]

#: scikit-learn's defaults, which lfd does not change.
TOL, REG_COVAR = 1e-3, 1e-6


def covers(covariance_type: str, init_params: str) -> bool:
    """Whether lfd's EM fits these options (else scikit-learn's estimator does): full covariances, k-means start."""
    return covariance_type == "full" and init_params == "kmeans"


@dataclass(frozen=True)
class Mixture:
    """A fitted mixture, named as scikit-learn names a fitted estimator's attributes.

    Attributes
    ----------
    weights_ : array, shape (n_components,)
    means_ : array, shape (n_components, n_features)
    covariances_ : array, shape (n_components, n_features, n_features)
    precisions_cholesky_ : array, shape (n_components, n_features, n_features)
        Upper-triangular ``P`` with ``P P^T`` the inverse covariance.
    converged_ : bool
    n_iter_ : int
    lower_bound_ : float
        The last iteration's lower bound: the variational bound (``bayesian``) or the mean log-likelihood per row.
    bayesian : bool
    """

    weights_: np.ndarray
    means_: np.ndarray
    covariances_: np.ndarray
    precisions_cholesky_: np.ndarray
    converged_: bool
    n_iter_: int
    lower_bound_: float
    bayesian: bool
    covariance_type: str = "full"

    @property
    def n_components(self) -> int:
        return len(self.weights_)

    def bic(self, X: np.ndarray) -> float:
        """``GaussianMixture.bic``: ``-2 n mean(log p(x)) + p log n``, p the free parameters (plain mixture only).

        Parameters
        ----------
        X : array, shape (n_rows, n_features)
        """
        if self.bayesian:
            raise TypeError("bic: a plain (bayesian=False) mixture's criterion; this mixture is bayesian")
        Xt = np.array(np.asarray(X, dtype=np.float64).T, order="C")
        n_features, n_samples = Xt.shape
        k = self.n_components
        terms = np.stack([_log_det(self.precisions_cholesky_), np.log(self.weights_)])
        log_norm = np.empty(n_samples)
        _e_step(Xt, _projected(self.means_, self.precisions_cholesky_), self.precisions_cholesky_,
                n_features * math.log(2 * math.pi), terms, np.empty((k, n_samples)), log_norm, np.empty(k),
                np.empty((k, n_features)))
        parameters = int(k * n_features * (n_features + 1) / 2.0 + n_features * k + k - 1)
        return float(-2 * float(np.mean(log_norm)) * n_samples + parameters * math.log(n_samples))


def fit_mixture(
    X: np.ndarray,
    n_components: int,
    *,
    bayesian: bool,
    weight_concentration_prior: float | None = None,
    covariance_type: str = "full",
    init_params: str = "kmeans",
    max_iter: int = 100,
    random_state=None,
):
    """scikit-learn's ``BayesianGaussianMixture`` (``bayesian``) or ``GaussianMixture``, fitted on ``X``.

    Parameters
    ----------
    X : array, shape (n_rows, n_features)
    n_components : int
    bayesian : bool
    weight_concentration_prior : float, optional
        The Dirichlet process' concentration (``bayesian`` only); None: 1 / n_components.
    covariance_type, init_params, max_iter, random_state
        scikit-learn's parameters of the same names.

    Returns
    -------
    Mixture or sklearn.mixture.GaussianMixture or sklearn.mixture.BayesianGaussianMixture
        A :class:`Mixture` where :func:`covers` the options, else the fitted scikit-learn estimator.

    Raises
    ------
    ValueError
        As scikit-learn raises them: fewer rows than components, a non-finite row, a covariance that is not
        positive definite.
    """
    if not covers(covariance_type, init_params):
        settings = dict(n_components=n_components, covariance_type=covariance_type, init_params=init_params,
                        max_iter=max_iter, random_state=random_state)
        if bayesian:
            return BayesianGaussianMixture(weight_concentration_prior=weight_concentration_prior, **settings).fit(X)
        return GaussianMixture(**settings).fit(X)
    X = np.array(X, dtype=np.float64, order="C")
    if X.ndim != 2 or len(X) < 2:
        raise ValueError(f"Expected a 2-D array of at least 2 rows, got shape {X.shape}")
    if not np.isfinite(X).all():
        raise ValueError("Input X contains NaN or infinity.")
    if len(X) < n_components:
        raise ValueError(f"Expected n_samples >= n_components but got n_components = {n_components}, "
                         f"n_samples = {len(X)}")
    model = _Bayesian(X, n_components, weight_concentration_prior) if bayesian else _Gaussian(X)
    Xt = np.ascontiguousarray(X.T)  # every kernel runs along the rows of one feature (or one component) at a time
    lower_bound, converged, n_iter = -np.inf, False, 0
    # one thread: KMeans' OpenMP threads and the BLAS threads of the 4 x 4 solves only wait for each other
    with threadpool_limits(limits=1):
        resp = _kmeans_responsibilities(X, n_components, random_state)
        model.m_step(Xt, resp, *_moments(Xt, resp))
        log_norm = np.empty(len(X))
        counts, sums = np.empty(n_components), np.empty((n_components, X.shape[1]))
        for n_iter in range(1, max_iter + 1):
            previous = lower_bound
            entropy = _e_step(Xt, _projected(model.means, model.precisions_chol), model.precisions_chol,
                              X.shape[1] * math.log(2 * math.pi), model.terms(), resp, log_norm, counts, sums)
            model.m_step(Xt, resp, counts, sums)
            lower_bound = model.lower_bound(entropy, log_norm)
            if abs(lower_bound - previous) < TOL:
                converged = True
                break
    if max_iter > 0 and not converged:
        warnings.warn("Best performing initialization did not converge. Try different init parameters, or "
                      "increase max_iter, tol, or check for degenerate data.", ConvergenceWarning, stacklevel=2)
    return Mixture(model.weights(), model.means, model.covariances, model.precisions_chol, converged, n_iter,
                   float(lower_bound), bayesian)


def _kmeans_responsibilities(X: np.ndarray, n_components: int, random_state) -> np.ndarray:
    """scikit-learn's ``init_params="kmeans"``: one-hot responsibilities of KMeans' labels, transposed: (K, n_rows)."""
    labels = KMeans(n_clusters=n_components, n_init=1, random_state=check_random_state(random_state)).fit(X).labels_
    resp = np.zeros((n_components, len(X)))
    resp[labels, np.arange(len(X))] = 1
    return resp


def _gaussian_parameters(Xt: np.ndarray, resp: np.ndarray, counts: np.ndarray,
                         sums: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """scikit-learn's ``_estimate_gaussian_parameters`` (full) from the rows' sums (:func:`_moments`): counts (K,),
    means (K, d), covariances (K, d, d)."""
    counts = counts + 10 * np.finfo(resp.dtype).eps
    means = sums / counts[:, np.newaxis]
    covariances = _scatter(Xt, resp, means) / counts[:, np.newaxis, np.newaxis]
    diagonal = np.arange(Xt.shape[0])
    covariances[:, diagonal, diagonal] += REG_COVAR
    return counts, means, covariances


def _precisions_cholesky(covariances: np.ndarray) -> np.ndarray:
    """Per component the transposed inverse of the covariance's lower Cholesky factor, shape (K, d, d)."""
    n_features = covariances.shape[1]
    out = np.empty_like(covariances)
    for k, covariance in enumerate(covariances):
        try:
            factor = cholesky(covariance, lower=True)
        except np.linalg.LinAlgError:
            raise ValueError("Fitting the mixture model failed because some components have ill-defined empirical "
                             "covariance (for instance caused by singleton or collapsed samples). Try to decrease "
                             "the number of components, increase reg_covar, or scale the input data.") from None
        out[k] = solve_triangular(factor, np.eye(n_features), lower=True).T
    return out


def _log_det(precisions_chol: np.ndarray) -> np.ndarray:
    """Sum of the logs of each factor's diagonal, shape (K,)."""
    k, n_features, _ = precisions_chol.shape
    return np.sum(np.log(precisions_chol.reshape(k, -1)[:, :: n_features + 1]), axis=1)


def _projected(means: np.ndarray, precisions_chol: np.ndarray) -> np.ndarray:
    """``mu_k @ P_k`` per component, shape (K, d)."""
    return np.stack([mean @ factor for mean, factor in zip(means, precisions_chol, strict=True)])


class _Gaussian:
    """``GaussianMixture``'s parameters and updates (full covariances)."""

    def __init__(self, X: np.ndarray) -> None:
        self.n_samples = len(X)
        self.started = False

    def m_step(self, Xt: np.ndarray, resp: np.ndarray, counts: np.ndarray, sums: np.ndarray) -> None:
        counts, self.means, self.covariances = _gaussian_parameters(Xt, resp, counts, sums)
        self.mixing = counts / (self.n_samples if not self.started else np.sum(counts))
        self.started = True
        self.precisions_chol = _precisions_cholesky(self.covariances)

    def terms(self) -> np.ndarray:
        """What the E-step adds to ``-0.5 (d log 2 pi + |y|^2)``, in order, shape (n_terms, K)."""
        return np.stack([_log_det(self.precisions_chol), np.log(self.mixing)])

    def lower_bound(self, entropy: float, log_norm: np.ndarray) -> float:
        return float(np.mean(log_norm))

    def weights(self) -> np.ndarray:
        return self.mixing


class _Bayesian:
    """``BayesianGaussianMixture``'s variational parameters and updates (Dirichlet process, full covariances)."""

    def __init__(self, X: np.ndarray, n_components: int, weight_concentration_prior: float | None) -> None:
        self.concentration_prior = 1.0 / n_components if weight_concentration_prior is None else \
            weight_concentration_prior
        self.mean_precision_prior = 1.0
        self.mean_prior = X.mean(axis=0)
        self.dof_prior = X.shape[1]
        self.covariance_prior = np.atleast_2d(np.cov(X.T))

    def m_step(self, Xt: np.ndarray, resp: np.ndarray, counts: np.ndarray, sums: np.ndarray) -> None:
        counts, xk, sk = _gaussian_parameters(Xt, resp, counts, sums)
        self.concentration = (1.0 + counts,
                              self.concentration_prior + np.hstack((np.cumsum(counts[::-1])[-2::-1], 0)))
        self.mean_precision = self.mean_precision_prior + counts
        self.means = (self.mean_precision_prior * self.mean_prior + counts[:, np.newaxis] * xk) / \
            self.mean_precision[:, np.newaxis]
        self.dof = self.dof_prior + counts
        n_components, n_features = xk.shape
        self.covariances = np.empty((n_components, n_features, n_features))
        for k in range(n_components):
            diff = xk[k] - self.mean_prior
            self.covariances[k] = (self.covariance_prior + counts[k] * sk[k]
                                   + counts[k] * self.mean_precision_prior / self.mean_precision[k]
                                   * np.outer(diff, diff))
        self.covariances /= self.dof[:, np.newaxis, np.newaxis]
        self.precisions_chol = _precisions_cholesky(self.covariances)
        self.log_det = _log_det(self.precisions_chol)
        self.half_dof_log = 0.5 * n_features * np.log(self.dof)
        self.digamma_dof = np.sum(digamma(0.5 * (self.dof - np.arange(0, n_features)[:, np.newaxis])), 0)

    def terms(self) -> np.ndarray:
        n_features = self.means.shape[1]
        a, b = self.concentration
        digamma_sum = digamma(a + b)
        log_weights = digamma(a) - digamma_sum + np.hstack((0, np.cumsum(digamma(b) - digamma_sum)[:-1]))
        log_lambda = n_features * np.log(2.0) + self.digamma_dof
        return np.stack([self.log_det, -self.half_dof_log, 0.5 * (log_lambda - n_features / self.mean_precision),
                         log_weights])

    def lower_bound(self, entropy: float, log_norm: np.ndarray) -> float:
        n_features = self.means.shape[1]
        log_det = self.log_det - self.half_dof_log
        log_wishart = np.sum(-(self.dof * log_det + self.dof * n_features * 0.5 * math.log(2.0)
                               + np.sum(gammaln(0.5 * (self.dof - np.arange(n_features)[:, np.newaxis])), 0)))
        log_norm_weight = -np.sum(betaln(*self.concentration))
        return float(-entropy - log_wishart - log_norm_weight
                     - 0.5 * n_features * np.sum(np.log(self.mean_precision)))

    def weights(self) -> np.ndarray:
        a, b = self.concentration
        total = a + b
        weights = a / total * np.hstack((1, np.cumprod((b / total)[:-1])))
        return weights / np.sum(weights)


@numba.njit(cache=True, nogil=True, inline="always")
def _numpy_sum_block(values, n):  # pragma: no cover - compiled
    """``values[:n].sum()`` in numpy's pairwise order, n <= 128: one running sum below 8 terms, else 8 of them."""
    if n < 8:
        total = -0.0
        for i in range(n):
            total += values[i]
        return total
    r0, r1, r2, r3 = values[0], values[1], values[2], values[3]
    r4, r5, r6, r7 = values[4], values[5], values[6], values[7]
    i = 8
    while i < n - n % 8:
        r0 += values[i]
        r1 += values[i + 1]
        r2 += values[i + 2]
        r3 += values[i + 3]
        r4 += values[i + 4]
        r5 += values[i + 5]
        r6 += values[i + 6]
        r7 += values[i + 7]
        i += 8
    total = ((r0 + r1) + (r2 + r3)) + ((r4 + r5) + (r6 + r7))
    while i < n:
        total += values[i]
        i += 1
    return total


@numba.njit(cache=True, nogil=True)
def _numpy_sum_halves(values, n):  # pragma: no cover - compiled
    """``values[:n].sum()`` in numpy's pairwise order, n > 128: the sums of two halves (a multiple of 8 first)."""
    half = n // 2
    half -= half % 8
    rest = values[half:]
    left = _numpy_sum_block(values, half) if half <= 128 else _numpy_sum_halves(values, half)
    right = _numpy_sum_block(rest, n - half) if n - half <= 128 else _numpy_sum_halves(rest, n - half)
    return left + right


#: The sums over rows run in LANES interleaved running sums (every LANES-th row each: independent, so they
#: vectorize), added in order at the end, then the last rows.
LANES = 8

#: Rows per block of the E-step: the block's weighted log densities (K, CHUNK) stay in the first-level cache.
CHUNK = 256


@numba.njit(cache=True, nogil=True)
def _e_step(Xt, projected, precisions_chol, constant, terms, resp, log_norm, counts, sums):  # pragma: no cover
    """The E-step on every row, and the sums of the next M-step.

    ``resp`` (K, n) gets the responsibilities, ``log_norm`` (n,) each row's log-sum-exp of the weighted log
    densities, ``counts`` (K,) and ``sums`` (K, d) the responsibilities' sums (:func:`_moments`); returns
    ``sum(resp * log_resp)``. ``Xt`` is the rows transposed, (d, n).

    The weighted log density of row x and component k is ``-0.5 (constant + |x P_k - projected_k|^2)`` plus
    ``terms[0, k]``, ``terms[1, k]``, ... added in that order (scikit-learn's sequence of array operations), the
    squared norm summed over the features in order; the log-sum-exp is scikit-learn's ``_logsumexp``:
    ``log1p(s) + log(m) + max`` with m the count of components at the maximum and s the sum of the others'
    ``exp(w - max)`` (numpy's order) over m. A responsibility is ``exp(w - max) / (m (1 + s))``, which is
    ``exp(w - log-sum-exp)`` without a second exponential.
    """
    n_features, n_samples = Xt.shape
    n_components = projected.shape[0]
    weighted = np.empty((n_components, CHUNK))
    value = np.empty(CHUNK)
    shifted = np.empty(n_components)
    count_lanes = np.zeros(n_components * LANES)  # (K, LANES) and (K, d, LANES), flat (:func:`_accumulate`)
    sum_lanes = np.zeros(n_components * n_features * LANES)
    whole = n_samples - n_samples % LANES
    entropy = 0.0
    for start in range(0, n_samples, CHUNK):
        size = min(CHUNK, n_samples - start)
        for k in range(n_components):
            w = weighted[k, :size]  # views from index 0: every index is known to be in range, the loops vectorize
            v = value[:size]
            w[:] = -0.0
            for j in range(n_features):  # (x P)_j: P is upper triangular, the zeros below add nothing
                v[:] = 0.0
                for i in range(j + 1):
                    factor = precisions_chol[k, i, j]
                    x = Xt[i, start : start + size]
                    for q in range(size):
                        v[q] += x[q] * factor
                mean = projected[k, j]
                for q in range(size):
                    w[q] += (v[q] - mean) ** 2
            for q in range(size):
                w[q] = -0.5 * (constant + w[q])
            for t in range(terms.shape[0]):
                term = terms[t, k]
                for q in range(size):
                    w[q] += term
        for q in range(size):
            largest = weighted[0, q]
            for k in range(1, n_components):
                largest = max(largest, weighted[k, q])
            shift = largest if np.isfinite(largest) else 0.0
            ties = 0
            for k in range(n_components):
                if weighted[k, q] == largest:
                    ties += 1
                    shifted[k] = 0.0
                else:
                    exponent = weighted[k, q] - shift
                    shifted[k] = math.exp(exponent) if exponent > -746.0 else 0.0  # exp underflows to 0 below
            if n_components <= 128:
                total = _numpy_sum_block(shifted, n_components)
            else:
                total = _numpy_sum_halves(shifted, n_components)
            if total != 0.0:
                total /= ties
            norm = math.log1p(total) + (math.log(ties) if ties > 1 else 0.0) + largest
            log_norm[start + q] = norm
            scale = 1.0 / (ties * (1.0 + total))
            for k in range(n_components):
                r = (1.0 if weighted[k, q] == largest else shifted[k]) * scale
                resp[k, start + q] = r
                entropy += r * (weighted[k, q] - norm)
        _accumulate(Xt, resp, start, min(start + size, whole), count_lanes, sum_lanes)
    _reduce(Xt, resp, whole, count_lanes, sum_lanes, counts, sums)
    return entropy


@numba.njit(cache=True, nogil=True)
def _moments(Xt, resp):  # pragma: no cover - compiled
    """``resp.sum(axis=1)`` (K,) and ``resp @ Xt.T`` (K, d), summed in :data:`LANES` running sums.

    Parameters: ``Xt`` (d, n) the rows transposed, ``resp`` (K, n) the responsibilities.
    """
    n_features, n_samples = Xt.shape
    n_components = resp.shape[0]
    count_lanes = np.zeros(n_components * LANES)  # (K, LANES) and (K, d, LANES), flat (:func:`_accumulate`)
    sum_lanes = np.zeros(n_components * n_features * LANES)
    whole = n_samples - n_samples % LANES
    _accumulate(Xt, resp, 0, whole, count_lanes, sum_lanes)
    counts = np.empty(n_components)
    sums = np.empty((n_components, n_features))
    _reduce(Xt, resp, whole, count_lanes, sum_lanes, counts, sums)
    return counts, sums


@numba.njit(cache=True, nogil=True, inline="always")
def _accumulate(Xt, resp, start, stop, count_lanes, sum_lanes):  # pragma: no cover - compiled
    """Add rows ``start:stop`` (whole blocks of :data:`LANES`) to the running sums of :func:`_moments`:
    ``count_lanes[k LANES + lane]`` and ``sum_lanes[(k d + i) LANES + lane]``, flat (plain address arithmetic, a
    fifth faster than through 2-D and 3-D arrays), each lane's sum in the rows' order."""
    n_features = Xt.shape[0]
    for k in range(resp.shape[0]):
        r = resp[k, start:stop]
        at = k * LANES
        for block in range(0, stop - start, LANES):
            for lane in range(LANES):
                count_lanes[at + lane] += r[block + lane]
        for i in range(n_features):
            x = Xt[i, start:stop]
            at = (k * n_features + i) * LANES
            for block in range(0, stop - start, LANES):
                for lane in range(LANES):
                    sum_lanes[at + lane] += r[block + lane] * x[block + lane]


@numba.njit(cache=True, nogil=True, inline="always")
def _reduce(Xt, resp, whole, count_lanes, sum_lanes, counts, sums):  # pragma: no cover - compiled
    """``counts`` (K,) and ``sums`` (K, d): the running sums added in order, then the rows from ``whole`` on."""
    n_features, n_samples = Xt.shape
    for k in range(resp.shape[0]):
        total = 0.0
        for lane in range(LANES):
            total += count_lanes[k * LANES + lane]
        for n in range(whole, n_samples):
            total += resp[k, n]
        counts[k] = total
        for i in range(n_features):
            total = 0.0
            for lane in range(LANES):
                total += sum_lanes[(k * n_features + i) * LANES + lane]
            for n in range(whole, n_samples):
                total += resp[k, n] * Xt[i, n]
            sums[k, i] = total


@numba.njit(cache=True, nogil=True)
def _scatter(Xt, resp, means):  # pragma: no cover - compiled
    """Per component ``sum_n (resp[k, n] (x_n - mu_k)) (x_n - mu_k)^T``, shape (K, d, d): scikit-learn's
    ``(resp[:, k] * diff.T) @ diff``, the upper triangle's products ``(r diff_i) diff_j`` (i <= j) mirrored below,
    summed over the rows in :data:`LANES` running sums, those added in order, then the last rows.

    The rows go by blocks of :data:`CHUNK` (whole blocks of LANES): each component's ``diff`` and ``r diff`` of the
    block first, one flat array each (feature i at ``i * CHUNK``), then each product's running sums, held in one flat
    array too (``lanes[k, i, j, lane]`` at ``((k d + i) d + j) LANES + lane``): flat indices into arrays made here
    compile to plain address arithmetic, a quarter faster than the same sums through 2-D and 4-D views.

    Parameters: ``Xt`` (d, n) the rows transposed, ``resp`` (K, n), ``means`` (K, d).
    """
    n_features, n_samples = Xt.shape
    n_components = means.shape[0]
    lanes = np.zeros(n_components * n_features * n_features * LANES)
    diff = np.empty(n_features * CHUNK)
    weighted = np.empty(n_features * CHUNK)
    whole = n_samples - n_samples % LANES
    for start in range(0, whole, CHUNK):
        size = min(CHUNK, whole - start)
        for k in range(n_components):
            r = resp[k, start : start + size]
            for i in range(n_features):
                x, mean, at = Xt[i, start : start + size], means[k, i], i * CHUNK
                for q in range(size):
                    value = x[q] - mean
                    diff[at + q] = value
                    weighted[at + q] = r[q] * value
            for i in range(n_features):
                for j in range(i, n_features):
                    at, w_i, d_j = ((k * n_features + i) * n_features + j) * LANES, i * CHUNK, j * CHUNK
                    for block in range(0, size, LANES):
                        for lane in range(LANES):
                            lanes[at + lane] += weighted[w_i + block + lane] * diff[d_j + block + lane]
    out = np.empty((n_components, n_features, n_features))
    for k in range(n_components):
        for i in range(n_features):
            for j in range(i, n_features):
                at = ((k * n_features + i) * n_features + j) * LANES
                total = 0.0
                for lane in range(LANES):
                    total += lanes[at + lane]
                for n in range(whole, n_samples):
                    total += (resp[k, n] * (Xt[i, n] - means[k, i])) * (Xt[j, n] - means[k, j])
                out[k, i, j] = total
                out[k, j, i] = total
    return out
