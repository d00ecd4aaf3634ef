"""GMR: a Gaussian mixture on ``[phase, x]`` and Gaussian mixture regression of ``x`` given the phase.

All demos' rows ``[phase, x]`` are stacked and fitted with a Gaussian mixture; the barycenter is the conditional
mean of ``x`` at ``n_points`` phases in [0, 1], and its conditional covariance comes back too. Two fits:

- ``mixture="gaussian"`` (the default): scikit-learn's ``GaussianMixture`` with exactly ``n_components``
  components, or with ``n_components="auto"`` the count of :data:`AUTO_COMPONENTS` (capped by the rows) of least
  BIC (Schwarz 1978; ``GaussianMixture.bic``: ``-2 log L + p log n``, p the mixture's free parameters), scored on
  at most :data:`AUTO_ROWS` rows (every k-th, for speed), the chosen count then fitted on all rows.
- ``mixture="bayesian"``: the authors' ``BayesianGaussianMixture`` (``weight_concentration_prior=0.01``, 5
  components in the paper, :data:`PAPER`). Its Dirichlet prior prunes components, so ``n_components`` is only an
  upper bound there: on a closed loop it keeps few, and the curve cuts the loop's corners (issue 20).

``keep_endpoints=True`` moves the regression onto the demonstrations' mean start and mean goal, as movement-primitive
users expect: ``mean(p) + (1 - p) (start - mean(0)) + p (goal - mean(1))`` (GMR alone keeps neither).

The phase decides the method: normalized time (TIME/GMR), normalized arc length (SS/GMR), or a DTW path onto a
reference demo (DTW/GMR), in one of two constructions:

- ``"dtw"``, the authors' dtw_gmr.py: ``path = dtw_path(demo, reference)``; every pair ``(i, j)`` of the path gives
  one row ``[u, demo[i]]``, with ``u = linspace(0, 1, len(path))`` along that demo's path. Repeated demo samples
  (pauses, the many-to-one stretches of the path) stay as rows; nothing is averaged.
- ``"dtw_average"``: each demo carried onto the reference's index (the mean of the demo samples matched to each
  reference sample, :func:`~lfd.align._grid.warp_onto`), the phase being the normalized reference index.

Regression (per component k with weight pi_k, mean (mu_p, mu_x), covariance blocks S_pp, S_px, S_xx):
``h_k(p) ~ pi_k N(p; mu_p, S_pp)``, ``m_k(p) = mu_x + S_xp (p - mu_p) / S_pp``, ``C_k = S_xx - S_xp S_px / S_pp``;
``mean(p) = sum_k h_k m_k`` and ``cov(p) = sum_k h_k (C_k + m_k m_k^T) - mean mean^T``.

References
----------
Calinon, S., Guenter, F., & Billard, A. (2007). On learning, representing, and generalizing a task in a humanoid
robot. *IEEE Transactions on Systems, Man, and Cybernetics, Part B* 37(2), 286-298.
"""

from __future__ import annotations

import warnings

import numpy as np
from scipy.special import logsumexp
from sklearn.exceptions import ConvergenceWarning
from sklearn.mixture import BayesianGaussianMixture, GaussianMixture
from threadpoolctl import threadpool_limits

from lfd.align._grid import domain, normalized_parameter, warp_onto
from lfd.align._mixture import Mixture, fit_mixture
from lfd.align.base import Aligner, Alignment
from lfd.align.orientation import TangentSpace
from lfd.demos import DemoError, DemoSet
from lfd.metrics.dtw import dtw_path

__all__ = ["AUTO_COMPONENTS", "GMR", "PAPER", "regress"]

PHASES = ("auto", "time", "arc_length", "dtw", "dtw_average")
MIXTURES = ("gaussian", "bayesian")

#: The counts ``n_components="auto"`` chooses among (by BIC), those above the number of rows left out.
AUTO_COMPONENTS = (2, 4, 8, 16, 32)

#: ``n_components="auto"`` scores the counts on at most this many rows (every k-th), then fits the best on all rows.
AUTO_ROWS = 1000

#: The authors' mixture (ss_gmr.py, dtw_gmr.py): every reproduction of the paper uses it (conf/align/gmr_paper.yaml).
PAPER = {"mixture": "bayesian", "n_components": 5, "weight_concentration_prior": 0.01, "keep_endpoints": False,
         "max_iter": 150, "covariance_type": "full", "init_params": "kmeans", "random_state": 0}


def regress(
    weights: np.ndarray, means: np.ndarray, covariances: np.ndarray, phases: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Gaussian mixture regression of the outputs given a scalar input (the first coordinate).

    Parameters
    ----------
    weights : array, shape (n_components,)
    means : array, shape (n_components, 1 + n_dims)
        Input first, outputs after.
    covariances : array, shape (n_components, 1 + n_dims, 1 + n_dims)
    phases : array, shape (n_points,)

    Returns
    -------
    mean : array, shape (n_points, n_dims)
    covariance : array, shape (n_points, n_dims, n_dims)
    """
    var_p = covariances[:, 0, 0]  # (K,)
    cov_xp = covariances[:, 1:, 0]  # (K, d)
    offset = phases[:, None] - means[None, :, 0]  # (n, K)
    with np.errstate(divide="ignore"):
        log_h = np.log(weights)[None, :] - 0.5 * (np.log(2 * np.pi * var_p)[None, :] + offset**2 / var_p[None, :])
    h = np.exp(log_h - logsumexp(log_h, axis=1, keepdims=True))  # (n, K)
    m = means[None, :, 1:] + offset[:, :, None] * (cov_xp / var_p[:, None])[None]  # (n, K, d)
    c = covariances[:, 1:, 1:] - np.einsum("ki,kj->kij", cov_xp, cov_xp) / var_p[:, None, None]  # (K, d, d)
    mean = np.einsum("nk,nkd->nd", h, m)
    second = np.einsum("nk,kij->nij", h, c) + np.einsum("nk,nki,nkj->nij", h, m, m)
    return mean, second - np.einsum("ni,nj->nij", mean, mean)


class GMR(Aligner):
    """GMM / GMR barycenter on a phase grid.

    Parameters
    ----------
    phase : {"auto", "time", "arc_length", "dtw", "dtw_average"}
        ``"auto"`` is arc length when every demo carries ``s`` (after spatial sampling), else time. ``"dtw"`` and
        ``"dtw_average"`` warp every demo onto demo ``reference`` with ``lfd.metrics.dtw.dtw_path`` (DTW/GMR): the
        authors' rows, one per path pair, or the reference-index average (see the module docstring).
    reference : int
        Reference demo of the DTW phase (recording 0 unless chosen otherwise).
    n_components : int or "auto"
        GMM components G: with ``mixture="gaussian"`` the number fitted (at most the number of rows ``[phase, x]``
        of the set, else the fit refuses), ``"auto"`` the count of least BIC among :data:`AUTO_COMPONENTS`; with
        ``"bayesian"`` an upper bound (5 in the paper).
    n_points : int
        Phase grid of the regression (150 in the authors' scripts).
    mixture : {"gaussian", "bayesian"}
        ``GaussianMixture`` (the count is the count) or the authors' ``BayesianGaussianMixture``.
    keep_endpoints : bool
        Move the barycenter onto the demos' mean start and mean goal (module docstring).
    max_iter, weight_concentration_prior, covariance_type, init_params, random_state
        The mixture's settings; ``weight_concentration_prior`` is the Dirichlet prior of ``"bayesian"`` only (None:
        scikit-learn's 1 / n_components). :data:`PAPER` holds the authors' (max_iter=150, prior 0.01, "full",
        "kmeans", random_state=0): ``GMR(**PAPER)``.

    Notes
    -----
    ``learned`` holds ``covariance`` (n_points, n_dims, n_dims), the conditional covariance along the barycenter;
    ``phase_grid`` (n_points,); ``phase`` (the one used); the mixture's ``weights``, ``means``, ``covariances``
(``n_components`` of them with ``"gaussian"``), ``n_components`` (the count fitted), with ``"auto"`` also ``bic``
(count -> BIC);
    with a DTW phase also ``paths`` ((n_pairs, 2) pairs (reference index, demo index)). ``aligned`` is each demo's
    rows (phase, position) interpolated at the grid phases. ``converged`` is the mixture's.

    Pose demos: the orientations join the positions as tangent coordinates at the set's mean rotation (log map in,
    exponential map out; :class:`lfd.align.orientation.TangentSpace`, which states where that holds), so the mixture
    is on ``[phase, x, r]``; ``barycenter_q`` and ``aligned_q`` come back as quaternions, ``learned`` adds
    ``orientation_base`` (4,) and ``orientation_covariance`` (n_points, 3, 3) in rad^2 in that tangent space.
    """

    name = "gmr"
    min_demos = 1
    orientation = True

    def __init__(
        self,
        phase: str = "auto",
        reference: int = 0,
        n_components: int | str = "auto",
        n_points: int = 150,
        mixture: str = "gaussian",
        keep_endpoints: bool = True,
        max_iter: int = 150,
        weight_concentration_prior: float | None = None,
        covariance_type: str = "full",
        init_params: str = "kmeans",
        random_state: int | None = 0,
    ) -> None:
        from lfd._arguments import ArgumentError, count, one_of

        n_components = count("n_components", n_components, 1, words=("auto",))
        one_of("mixture", mixture, MIXTURES)
        if mixture == "bayesian" and n_components == "auto":
            raise ArgumentError("n_components", n_components, "needs mixture='gaussian' (the bayesian mixture prunes on "
                                "its own)")
        self.phase = one_of("phase", phase, PHASES)
        self.reference = reference
        self.n_components = n_components
        self.n_points = count("n_points", n_points, 2)
        self.mixture = mixture
        self.keep_endpoints = keep_endpoints
        self.max_iter = count("max_iter", max_iter, 1)
        self.weight_concentration_prior = weight_concentration_prior
        self.covariance_type = covariance_type
        self.init_params = init_params
        self.random_state = random_state

    def _phases(self, demos: DemoSet) -> tuple[str, list[np.ndarray], list[np.ndarray], list[np.ndarray]]:
        """Each demo's rows as (phase (n_i,), positions (n_i, d)), and the DTW paths when used."""
        if not self.phase.startswith("dtw"):
            phase = domain(demos, self.phase)
            phases = []
            for index, demo in enumerate(demos):
                try:
                    phases.append(normalized_parameter(demo, phase))
                except DemoError as error:
                    raise DemoError(f"{demos.where(index)} ('{demo.label}'): {str(error).split(': ', 1)[1]}") from None
            return phase, phases, [demo.x for demo in demos], []
        if not 0 <= self.reference < len(demos):
            raise DemoError(f"set '{demos.name}' has {len(demos)} demos; reference {self.reference} does not exist")
        reference = demos[self.reference].x
        if self.phase == "dtw":  # dtw_gmr.py: dtw_path(demo, reference), pairs (demo index, reference index)
            pairs = [dtw_path(demo.x, reference)[0] for demo in demos]
            phases = [np.linspace(0.0, 1.0, len(pair)) for pair in pairs]
            rows = [demo.x[pair[:, 0]] for demo, pair in zip(demos, pairs, strict=True)]
            return "dtw", phases, rows, [pair[:, ::-1].copy() for pair in pairs]
        size = len(reference)
        paths = [dtw_path(reference, demo.x)[0] for demo in demos]
        warped = [warp_onto(path, demo.x, size) for path, demo in zip(paths, demos, strict=True)]
        return "dtw_average", [np.linspace(0.0, 1.0, size)] * len(demos), warped, paths

    def _fit(self, demos: DemoSet) -> Alignment:
        phase, phases, positions, paths = self._phases(demos)
        tangent, n_dims = TangentSpace.of_set(demos), demos.n_dims
        if tangent is not None:  # orientations ride along as tangent coordinates (rad), carried as the positions are
            vectors = tangent.log_set(demos)
            if phase == "dtw":
                vectors = [v[path[:, 1]] for v, path in zip(vectors, paths, strict=True)]
            elif paths:
                vectors = [warp_onto(path, v, len(positions[0])) for path, v in zip(paths, vectors, strict=True)]
            positions = [np.column_stack([x, v]) for x, v in zip(positions, vectors, strict=True)]
        rows = np.concatenate([np.column_stack([p, x]) for p, x in zip(phases, positions, strict=True)])
        mixture, bic = self._mixture(rows, demos.name)
        covariances = _full_covariances(mixture, rows.shape[1])
        grid = np.linspace(0.0, 1.0, self.n_points)
        barycenter, covariance = regress(mixture.weights_, mixture.means_, covariances, grid)
        if self.keep_endpoints:  # the demos' mean start and goal, the correction blended linearly along the phase
            start = np.mean([x[0] for x in positions], axis=0) - barycenter[0]
            goal = np.mean([x[-1] for x in positions], axis=0) - barycenter[-1]
            barycenter = barycenter + (1.0 - grid)[:, None] * start + grid[:, None] * goal
        aligned = np.stack(
            [np.column_stack([np.interp(grid, p, col) for col in x.T]) for p, x in zip(phases, positions, strict=True)]
        )
        pose = {}
        if tangent is not None:
            pose = {"barycenter_q": tangent.exp(barycenter[:, n_dims:]),
                    "aligned_q": tangent.exp(aligned[..., n_dims:])}
            barycenter, aligned = barycenter[:, :n_dims], aligned[..., :n_dims]
        learned = {
            "covariance": covariance[:, :n_dims, :n_dims],
            "phase_grid": grid,
            "phase": phase,
            "weights": mixture.weights_,
            "means": mixture.means_,
            "covariances": covariances,
            "n_components": int(mixture.n_components),
        }
        if bic:
            learned["bic"] = bic
        if paths:
            learned["paths"] = paths
        if tangent is not None:
            learned["orientation_base"] = tangent.base.as_quat()
            learned["orientation_covariance"] = covariance[:, n_dims:, n_dims:]
        return Alignment(barycenter, aligned, self.name, learned, converged=bool(mixture.converged_), **pose)

    def _mixture(self, rows: np.ndarray, name: str) -> tuple[Mixture | GaussianMixture | BayesianGaussianMixture, dict]:
        """The fitted mixture on ``rows`` (n_rows, 1 + d), and with ``n_components="auto"`` the BIC of each count.

        scikit-learn's mixture, fitted by lfd's compiled EM where :func:`lfd.align._mixture.covers` the options.
        """
        def fit(n_components: int, data: np.ndarray) -> Mixture | GaussianMixture | BayesianGaussianMixture:
            return fit_mixture(data, n_components, bayesian=self.mixture == "bayesian",
                               weight_concentration_prior=self.weight_concentration_prior,
                               covariance_type=self.covariance_type, init_params=self.init_params,
                               max_iter=self.max_iter, random_state=self.random_state)

        bic: dict[int, float] = {}
        # the mixture's linear algebra is on (1 + d)-sized matrices: BLAS threads only contend (10x slower under load)
        with warnings.catch_warnings(), threadpool_limits(limits=1, user_api="blas"):
            warnings.simplefilter("ignore", ConvergenceWarning)  # reported through ``converged`` and the base's log
            if self.mixture == "bayesian":
                mixture = fit(self.n_components, rows)
            elif self.n_components == "auto":  # BIC on at most AUTO_ROWS rows (every k-th), the best count on all
                scored = rows[:: -(-len(rows) // AUTO_ROWS)]
                for k in (k for k in AUTO_COMPONENTS if k <= len(scored)):
                    bic[k] = float(fit(k, scored).bic(scored))
                mixture = fit(min(bic, key=bic.get), rows)
            elif self.n_components > len(rows):
                raise DemoError(f"n_components={self.n_components}: more than the {len(rows)} points (rows [phase, x]) "
                                f"of set '{name}'; use at most {len(rows)}, or 'auto'")
            else:
                mixture = fit(self.n_components, rows)
        return mixture, bic


def _full_covariances(mixture: Mixture | GaussianMixture | BayesianGaussianMixture, n_features: int) -> np.ndarray:
    """The mixture's covariances as (n_components, n_features, n_features) whatever its covariance_type."""
    covariances = mixture.covariances_
    kind = mixture.covariance_type
    if kind == "full":
        return covariances
    if kind == "tied":
        return np.broadcast_to(covariances, (mixture.n_components, n_features, n_features)).copy()
    if kind == "diag":
        return np.stack([np.diag(row) for row in covariances])
    return covariances[:, None, None] * np.eye(n_features)[None]  # spherical
