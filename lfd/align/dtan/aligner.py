"""DTAN as an aligner: warp every demonstration by a learned CPA diffeomorphism, average the warped demos.

Each demo is first put on ``n_points`` samples uniform in its own normalized parameter (arc length after spatial
sampling, time otherwise) by linear interpolation, or, with ``bernstein_prep``, by the authors' SS/DTAN preparation
(a 15-function Bernstein least-squares fit evaluated at ``n_points``; :mod:`lfd.align.dtan.bernstein`). A DTAN is
trained on the group (:func:`~lfd.align.dtan.train.train_dtan`); the aligned demos are the warped demos and the
barycenter is their mean.

References
----------
R. Shapira Weber, M. Eyal, N. Skafte Detlefsen, O. Shriki, O. Freifeld, "Diffeomorphic Temporal Alignment Nets",
NeurIPS 2019.
"""

from __future__ import annotations

import numpy as np

from lfd._arguments import ArgumentError, count, one_of, positive
from lfd.align._grid import PARAMETERS, common_grid, domain, normalized_parameter
from lfd.align.base import Aligner, Alignment, as_finite
from lfd.align.dtan.bernstein import bernstein_resample
from lfd.align.dtan.net import receptive_field
from lfd.align.dtan.train import LOSSES, train_dtan
from lfd.demos import DemoSet

__all__ = ["DTAN"]

BERNSTEIN_FUNCTIONS = 15


class DTAN(Aligner):
    """Diffeomorphic Temporal Alignment Net barycenter.

    Parameters
    ----------
    n_points : int
        Samples of every demo fed to the net, and of the barycenter (150 in the authors' SS/DTAN script); at least
        the localization net's receptive field (:func:`~lfd.align.dtan.net.receptive_field`, 53). The demos
        themselves may be shorter: they are resampled to this grid first.
    n_cells : int
        Cells of the CPA tessellation of [0, 1], at least 2 (6 is the DTAN library's default, which the authors'
        SS/DTAN script kept).
    zero_boundary : bool
        Warps keep the end points.
    n_recurrences : int
        Applications of the localization net (warps compose).
    epochs : int
        Full-batch Adam steps.
    lr : float
        Adam learning rate.
    loss : {"variance", "mse_input"}
        ``"variance"``: within-class variance of the aligned demos (the DTAN objective); ``"mse_input"``:
        ``MSE(output, input)``, the loss of the authors' SS/DTAN script (keeps warps near identity).
    smoothness_prior : bool
        Add the Gaussian smoothness prior on the warps' parameters to the loss (the DTAN objective); the authors'
        SS/DTAN script has none.
    length_scale, prior_variance : float
        That prior's settings (DTAN's lambda_smooth and lambda_var), on standardized data.
    bernstein_prep : bool
        Prepare each demo by the 15-function Bernstein least-squares fit instead of linear interpolation.
    parameter : {"auto", "time", "arc_length"}
        What each demo is resampled on; ``"auto"`` is arc length when the demos carry ``s``.
    device : {"cpu", "cuda", "auto"}
        Where to train.
    seed : int
        Seeds the net's initialization (the same seed gives the same barycenter on the CPU).
    progress : bool
        Show a progress bar over epochs.

    Notes
    -----
    ``learned`` holds ``warps`` (n_demos, n_points): where on each demo's normalized parameter each aligned sample
    was read; ``thetas`` (n_demos, n_recurrences, theta_dim); ``loss_history`` (epochs,); ``prepared``
    (n_demos, n_points, n_dims): the demos as fed to the net.
    """

    name = "dtan"
    min_demos = 2

    def __init__(
        self,
        n_points: int = 150,
        n_cells: int = 16,
        zero_boundary: bool = True,
        n_recurrences: int = 1,
        epochs: int = 500,
        lr: float = 1e-3,
        loss: str = "variance",
        smoothness_prior: bool = True,
        length_scale: float = 0.1,
        prior_variance: float = 100.0,
        bernstein_prep: bool = False,
        parameter: str = "auto",
        device: str = "cpu",
        seed: int = 0,
        progress: bool = False,
    ) -> None:
        # the net sees every demo on the n_points grid, whatever its own length: that grid must clear the net
        self.n_points = count("n_points", n_points, 2)
        if self.n_points < receptive_field():
            raise ArgumentError("n_points", n_points, f"must be >= {receptive_field()}, the localization net's "
                                "receptive field (every demo is resampled to n_points before it reaches the net)")
        self.n_cells = count("n_cells", n_cells, 2)
        self.zero_boundary = zero_boundary
        self.n_recurrences = count("n_recurrences", n_recurrences, 1)
        self.epochs = count("epochs", epochs, 1)
        self.lr = positive("lr", lr)
        self.loss = one_of("loss", loss, LOSSES)
        self.smoothness_prior = smoothness_prior
        self.length_scale = length_scale
        self.prior_variance = prior_variance
        self.bernstein_prep = bernstein_prep
        self.parameter = one_of("parameter", parameter, PARAMETERS)
        self.device = device
        self.seed = seed
        self.progress = progress

    def _fit(self, demos: DemoSet) -> Alignment:
        if self.bernstein_prep:
            parameter = domain(demos, self.parameter)
            prepared = np.stack(
                [
                    bernstein_resample(normalized_parameter(demo, parameter), demo.x, self.n_points, BERNSTEIN_FUNCTIONS)
                    for demo in demos
                ]
            )
        else:
            prepared = common_grid(demos, self.n_points, self.parameter)
        training = train_dtan(
            prepared,
            n_cells=self.n_cells,
            zero_boundary=self.zero_boundary,
            n_recurrences=self.n_recurrences,
            epochs=self.epochs,
            lr=self.lr,
            loss=self.loss,
            smoothness_prior=self.smoothness_prior,
            length_scale=self.length_scale,
            prior_variance=self.prior_variance,
            device=self.device,
            seed=self.seed,
            progress=self.progress,
        )
        aligned = as_finite(training.aligned, self.name, "the aligned demos")
        return Alignment(
            barycenter=aligned.mean(axis=0),
            aligned=aligned,
            method=self.name,
            learned={
                "warps": training.positions,
                "thetas": training.thetas,
                "loss_history": training.loss_history,
                "prepared": prepared,
            },
        )
