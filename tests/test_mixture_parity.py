"""lfd's compiled EM (lfd.align._mixture) against its oracle, scikit-learn's fitted mixtures.

Oracle: ``sklearn.mixture.BayesianGaussianMixture`` and ``GaussianMixture`` fitted here on the same rows with the
same settings (the paper's: full covariances, k-means start, random_state 0). Equal to 1e-10 relative: weights,
means, covariances (absolute 1e-10 of the largest entry for entries near zero), the lower bound; equal exactly:
the iteration count and whether it converged.
"""

from __future__ import annotations

import warnings

import numpy as np
import pytest
from sklearn.exceptions import ConvergenceWarning
from sklearn.mixture import BayesianGaussianMixture, GaussianMixture

from lfd.align._mixture import Mixture, fit_mixture
from lfd.datasets import load_autolab, load_lasa
from lfd.metrics.dtw import dtw_path
from lfd.sampling import resample_time

PAPER = dict(covariance_type="full", init_params="kmeans", random_state=0)


def _blobs(seed: int, n_clusters: int, n_features: int, n_rows: int = 400) -> np.ndarray:
    """Gaussian clusters of different spreads and sizes, shuffled."""
    rng = np.random.default_rng(seed)
    centers = rng.normal(0.0, 3.0, size=(n_clusters, n_features))
    sizes = rng.integers(n_rows // (2 * n_clusters), 2 * n_rows // n_clusters, size=n_clusters)
    rows = np.concatenate([rng.normal(c, 0.2 + 0.5 * rng.random(), size=(s, n_features))
                           for c, s in zip(centers, sizes, strict=True)])
    return rows[rng.permutation(len(rows))]


def _fit_both(rows, n_components, bayesian, max_iter=150, prior=0.01):
    settings = dict(n_components=n_components, max_iter=max_iter, **PAPER)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", ConvergenceWarning)
        if bayesian:
            oracle = BayesianGaussianMixture(weight_concentration_prior=prior, **settings).fit(rows)
        else:
            oracle = GaussianMixture(**settings).fit(rows)
        own = fit_mixture(rows, n_components, bayesian=bayesian, weight_concentration_prior=prior,
                          max_iter=max_iter, **PAPER)
    return own, oracle


def _assert_same_fit(own, oracle):
    assert isinstance(own, Mixture)
    assert own.n_iter_ == oracle.n_iter_
    assert own.converged_ == oracle.converged_
    np.testing.assert_allclose(own.weights_, oracle.weights_, rtol=1e-10, atol=1e-10 * oracle.weights_.max())
    np.testing.assert_allclose(own.means_, oracle.means_, rtol=1e-10, atol=1e-10 * np.abs(oracle.means_).max())
    for mine, theirs in zip(own.covariances_, oracle.covariances_, strict=True):
        np.testing.assert_allclose(mine, theirs, rtol=1e-10, atol=1e-10 * np.abs(theirs).max())
    np.testing.assert_allclose(own.lower_bound_, oracle.lower_bound_, rtol=1e-10)


@pytest.mark.parametrize(("seed", "n_clusters", "n_features", "n_components", "max_iter", "prior"), [
    (0, 3, 2, 5, 150, 0.01),    # the paper's settings: 5 components on 3 clusters
    (1, 4, 3, 8, 150, 0.01),
    (2, 2, 4, 12, 150, 1e-3),   # a strong prior on 2 clusters prunes most of the 12 components
    (3, 5, 4, 5, 4, 0.01),      # stopped by max_iter before converging
    (4, 3, 3, 3, 150, None),    # scikit-learn's default prior, 1 / n_components
])
def test_bayesian_mixture_equals_sklearns(seed, n_clusters, n_features, n_components, max_iter, prior):
    own, oracle = _fit_both(_blobs(seed, n_clusters, n_features), n_components, True, max_iter, prior)
    _assert_same_fit(own, oracle)
    if max_iter == 4:
        assert not own.converged_
    if prior == 1e-3:
        assert np.sum(own.weights_ < 1e-3) >= 6  # the case does exercise pruning


@pytest.mark.parametrize(("seed", "n_clusters", "n_features", "n_components"), [(5, 3, 2, 3), (6, 4, 4, 6)])
def test_plain_mixture_and_its_bic_equal_sklearns(seed, n_clusters, n_features, n_components):
    rows = _blobs(seed, n_clusters, n_features)
    own, oracle = _fit_both(rows, n_components, False)
    _assert_same_fit(own, oracle)
    np.testing.assert_allclose(own.bic(rows), oracle.bic(rows), rtol=1e-10)


def test_dtw_gmr_rows_of_autolab_17(autolab_root):
    """The authors' DTW/GMR rows (dtw_gmr.py: [u along the path, demo sample]) of AutoLab 17, every 10th sample."""
    demos = [demo.x[::10] for demo in load_autolab(autolab_root, symbols=[17])[0]]
    rows = []
    for x in demos:
        path = dtw_path(x, demos[0])[0]
        rows.append(np.column_stack([np.linspace(0.0, 1.0, len(path)), x[path[:, 0]]]))
    own, oracle = _fit_both(np.concatenate(rows), 5, True)
    _assert_same_fit(own, oracle)


def test_time_gmr_rows_of_a_lasa_shape():
    """TIME/GMR's rows [normalized time, x] of LASA Angle resampled to 200 time steps."""
    demos = [resample_time(demo, 200) for demo in load_lasa(["Angle"])[0]]
    rows = np.concatenate([np.column_stack([(d.t - d.t[0]) / (d.t[-1] - d.t[0]), d.x]) for d in demos])
    own, oracle = _fit_both(rows, 5, True)
    _assert_same_fit(own, oracle)


def test_not_converging_warns_as_sklearn_does():
    with pytest.warns(ConvergenceWarning, match="did not converge"):
        fit_mixture(_blobs(7, 3, 2), 5, bayesian=True, weight_concentration_prior=0.01, max_iter=2, **PAPER)


def test_other_options_are_sklearns_own_estimator():
    rows = _blobs(8, 3, 2)
    own = fit_mixture(rows, 3, bayesian=True, covariance_type="diag", init_params="kmeans", random_state=0)
    oracle = BayesianGaussianMixture(n_components=3, covariance_type="diag", random_state=0).fit(rows)
    assert isinstance(own, BayesianGaussianMixture)
    np.testing.assert_array_equal(own.means_, oracle.means_)


@pytest.mark.parametrize("bayesian", [True, False])
def test_fewer_rows_than_components_is_refused_as_sklearn_refuses(bayesian):
    rows = _blobs(9, 2, 2)[:4]
    with pytest.raises(ValueError, match="Expected n_samples >= n_components"):
        fit_mixture(rows, 5, bayesian=bayesian, **PAPER)
    with pytest.raises(ValueError, match="Expected n_samples >= n_components"):
        (BayesianGaussianMixture if bayesian else GaussianMixture)(n_components=5).fit(rows)
