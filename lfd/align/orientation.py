"""The orientation part of a pose barycenter: quaternions on a common phase grid, their mean, and a tangent space.

Orientations are unit quaternions ``q`` (n, 4) in scipy's ``(x, y, z, w)`` order, carried by each demo beside its
positions. The aligners use this module so that positions keep their one code path:

- EUC (:class:`~lfd.align.Euclidean`): each demo's orientations are slerped (``scipy.spatial.transform.Slerp``, the
  shorter arc) at the same normalized-parameter grid as its positions (:func:`on_common_grid`), and the barycenter is
  the quaternion mean per grid sample (:func:`mean_path`): the eigenvector of the largest eigenvalue of
  ``sum_i q_i q_i^T`` (Markley et al. 2007; ``Rotation.mean`` computes the same), so ``q`` and ``-q`` weigh alike.
- GMR (:class:`~lfd.align.GMR`): the orientations enter the mixture as tangent coordinates
  ``r = log(q_bar^-1 q)`` (rotation vectors, rad) at the mean rotation ``q_bar`` of all samples
  (:class:`TangentSpace`), beside the positions, with the phase as input; the regressed ``r`` goes back by
  ``q = q_bar exp(r)``.

Where the tangent-space approximation holds
------------------------------------------
The log map at ``q_bar`` is one-to-one for rotations less than pi from it; averaging tangent vectors then
approximates the geodesic mean. For demos spread by ``sigma`` rad around an orientation ``rho`` rad from ``q_bar``
the two differ by about ``0.2 sigma^2 rho`` on average (measured with 6 demos: sigma = 0.15, rho = 1 gives 0.0035
rad; sigma = 0.3, rho = 1.57 gives 0.024 rad), and the approximation breaks down when ``rho + 2 sigma`` nears pi,
where a tangent vector flips to the far side. So :class:`TangentSpace` refuses a set with any orientation more than
``MAX_SPREAD`` = pi/2 rad (90 degrees) from the mean rotation, naming the demo and the sample; for such skills use
EUC (whose mean is taken per phase sample, where the demos are close) or split the skill.

References
----------
Markley, F. L., Cheng, Y., Crassidis, J. L., Oshman, Y. (2007). Averaging quaternions. *J. Guidance, Control, and
Dynamics* 30(4), 1193-1197.
Calinon, S. (2016). A tutorial on task-parameterized movement learning and retrieval. *Intelligent Service Robotics*
9(1), 1-29 (Riemannian GMR, tangent spaces of unit quaternions).
"""

from __future__ import annotations

import math
import numpy as np

from lfd.demos import DemoError, DemoSet
from lfd.sampling.resample import continuous_signs, slerp_at

__all__ = [
    "MAX_SPREAD",
    "TangentSpace",
    "check_orientation_output",
    "mean_path",
    "on_common_grid",
    "quaternion_mean",
]

#: Largest angle (rad) between any orientation of a set and its mean rotation that :class:`TangentSpace` accepts.
MAX_SPREAD = math.pi / 2


def check_orientation_output(alignment, demos: DemoSet, method: str) -> None:
    """The orientation part of the aligner contract: present exactly for pose demos, (M, 4) and (D, M, 4), unit."""
    q, aligned = alignment.barycenter_q, alignment.aligned_q
    if not demos.has_orientation:
        if q is not None or aligned is not None:
            raise DemoError(f"{method}: returned orientations for demos that carry none")
        return
    n_points = alignment.barycenter.shape[0]
    if q is None or q.shape != (n_points, 4):
        raise DemoError(f"{method}: barycenter orientation has shape {None if q is None else q.shape}, "
                        f"expected ({n_points}, 4)")
    if aligned is None or aligned.shape != (len(demos), n_points, 4):
        raise DemoError(f"{method}: aligned orientations have shape {None if aligned is None else aligned.shape}, "
                        f"expected ({len(demos)}, {n_points}, 4)")
    for values, what in ((q, "the barycenter orientation"), (aligned, "the aligned orientations")):
        if not np.isfinite(values).all() or np.abs(np.linalg.norm(values, axis=-1) - 1.0).max() > 1e-9:
            raise DemoError(f"{method}: {what} has non-finite or non-unit quaternions")


def quaternion_mean(q: np.ndarray) -> np.ndarray:
    """Eigenvector means of stacks of rotations.

    Parameters
    ----------
    q : array, shape (..., n, 4)
        Unit quaternions (x, y, z, w); the mean is over the ``n`` axis.

    Returns
    -------
    array, shape (..., 4)
        The unit eigenvector of the largest eigenvalue of ``sum_n q q^T``, with ``w >= 0``.
    """
    q = np.asarray(q, dtype=np.float64)
    scatter = np.einsum("...ni,...nj->...ij", q, q)
    _, vectors = np.linalg.eigh(scatter)  # eigenvalues ascending
    mean = vectors[..., :, -1]
    return np.where(mean[..., 3:4] < 0.0, -mean, mean)


def mean_path(series: np.ndarray) -> np.ndarray:
    """The quaternion mean of aligned orientation series, sample by sample.

    Parameters
    ----------
    series : array, shape (n_demos, n_points, 4)

    Returns
    -------
    array, shape (n_points, 4)
        :func:`quaternion_mean` of each sample across demos, signs continuous along the path.
    """
    return continuous_signs(quaternion_mean(np.swapaxes(np.asarray(series, dtype=np.float64), 0, 1)))


def on_common_grid(demos: DemoSet, n_points: int, parameter: str = "auto") -> np.ndarray | None:
    """Every demo's orientations at ``n_points`` uniform in its own normalized parameter, as :func:`common_grid`.

    Returns
    -------
    array, shape (n_demos, n_points, 4), or None
        None when the demos carry no orientation.
    """
    from lfd.align._grid import domain, normalized_parameter

    if not demos.has_orientation:
        return None
    parameter = domain(demos, parameter)
    grid = np.linspace(0.0, 1.0, n_points)
    return np.stack([slerp_at(grid, normalized_parameter(demo, parameter), demo.q) for demo in demos])


class TangentSpace:
    """Rotations as tangent coordinates (rotation vectors, rad) at a base rotation: ``r = log(base^-1 q)``.

    Parameters
    ----------
    base : array, shape (4,)
        The base rotation (x, y, z, w), e.g. the mean of a set (:meth:`of_set`).
    """

    def __init__(self, base: np.ndarray) -> None:
        from scipy.spatial.transform import Rotation  # scipy.spatial loads with the first pose set (0.4 s of CPU)

        self.base = Rotation.from_quat(np.asarray(base, dtype=np.float64))

    @classmethod
    def of_set(cls, demos: DemoSet) -> TangentSpace | None:
        """The tangent space at the mean rotation of every sample of ``demos``; None when they carry no orientation."""
        if not demos.has_orientation:
            return None
        return cls(quaternion_mean(np.concatenate([demo.q for demo in demos])))

    def log(self, q: np.ndarray, where: str = "orientations") -> np.ndarray:
        """Tangent coordinates (n, 3) of quaternions (n, 4); DemoError naming ``where`` beyond :data:`MAX_SPREAD`."""
        vectors = (self.base.inv() * type(self.base).from_quat(q)).as_rotvec()
        angles = np.linalg.norm(vectors, axis=1)
        far = int(np.argmax(angles))
        if angles[far] > MAX_SPREAD:
            raise DemoError(
                f"{where}: sample {far} is {angles[far]:.3f} rad ({math.degrees(angles[far]):.0f} deg) from the mean "
                f"rotation of the set; the tangent-space GMR needs every orientation within pi/2 rad of it "
                "(use the Euclidean aligner, whose quaternion mean is taken per phase sample, or split the skill)"
            )
        return vectors

    def exp(self, vectors: np.ndarray) -> np.ndarray:
        """Quaternions (..., 4) of tangent coordinates (..., 3): ``base exp(r)``, signs continuous along each path."""
        vectors = np.asarray(vectors, dtype=np.float64)
        flat = (self.base * type(self.base).from_rotvec(vectors.reshape(-1, 3))).as_quat()
        paths = flat.reshape(-1, vectors.shape[-2], 4)
        return np.stack([continuous_signs(path) for path in paths]).reshape(*vectors.shape[:-1], 4)

    def log_set(self, demos: DemoSet) -> list[np.ndarray]:
        """Each demo's tangent coordinates (n_i, 3); an orientation beyond :data:`MAX_SPREAD` names its demo."""
        return [self.log(demo.q, f"{demos.where(index)} ('{demo.label}')") for index, demo in enumerate(demos)]
