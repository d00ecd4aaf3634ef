"""Resample stages: the parametrization the aligner sees (raw time, uniform time, arc length by spatial sampling).

A resample stage is a callable ``stage(demos: DemoSet) -> DemoSet`` with two attributes: ``name`` (the config
choice, e.g. ``"ss"``) and ``domain`` (``"time"`` or ``"arc_length"``), which labels the metrics rows. What a stage
learns about a group (the optimal deltas) goes into the returned set's ``meta["resample"]``.

References
----------
G. Braglia, D. Tebaldi, A. E. Lazzaretti, L. Biagiotti, "Arc-Length-Based Warping for Robot Skill Synthesis from
Multiple Demonstrations", IROS 2025 (spatial sampling, Sec. III; optimal delta, Sec. III-A).
"""

from __future__ import annotations

from lfd._arguments import count, non_negative, positive
from lfd.demos import DemoSet

__all__ = ["NoResample", "OptimalSpatialResample", "SpatialResample", "TimeResample"]


def _with_meta(demos: DemoSet, original: DemoSet, **facts) -> DemoSet:
    """``demos`` with what the stage learned (``meta["resample"]``) and the recordings it came from
    (``meta["recordings"]``, which the metrics score every pipeline against)."""
    recordings = original.meta.get("recordings", original)
    return demos.replace_demos(demos.demos, meta={**original.meta, "resample": facts, "recordings": recordings})


class NoResample:
    """Keep the recordings as they are (time-parametrized)."""

    name = "none"
    domain = "time"

    def __call__(self, demos: DemoSet) -> DemoSet:
        return _with_meta(demos, demos, name=self.name)


class TimeResample:
    """Uniform in normalized time (:func:`lfd.resample_time`): the paper's time-domain baseline.

    Parameters
    ----------
    n_points : int
        Points per demonstration.
    """

    name = "time"
    domain = "time"

    def __init__(self, n_points: int = 200) -> None:
        self.n_points = count("n_points", n_points, 2)

    def __call__(self, demos: DemoSet) -> DemoSet:
        from lfd.sampling import resample_time

        out = demos.map(lambda demo: resample_time(demo, self.n_points), what="time resampling")
        return _with_meta(out, demos, name=self.name, n_points=self.n_points)


class SpatialResample:
    """Spatial sampling with one step for every demonstration (:func:`lfd.sample_set`).

    Parameters
    ----------
    delta : float
        Arc-length step, in the data's unit (m for AutoLab, unit box for scaled LASA).
    tolerance : float, optional
        Match tolerance gamma, in the data's unit; ``delta * tolerance_factor`` when omitted.
    include_end : bool
        Append each recording's last sample.
    n_points : int, optional
        Then resample each curve uniformly in arc length to this many points (equal lengths); keep the SS samples
        (ragged) when omitted.
    tolerance_factor : float, optional
        gamma as a multiple of delta when ``tolerance`` is omitted: ``1e-3`` by default
        (:func:`lfd.sampling.default_tolerance`), ``1e-2`` in the authors' SS scripts (ss_gmr.py, ss_dtan.py).
        Giving both ``tolerance`` and ``tolerance_factor`` is an error.
    lam : float, optional
        Pose demos (with orientations ``q``): the length scale (data unit per rad) of the pose distance
        ``sqrt(|dp|^2 + (lam theta)^2)`` that spatial sampling steps by (:func:`lfd.pose_spatial_sampling`); the stage
        is then named ``"ss_pose"``.
    """

    name = "ss"
    domain = "arc_length"

    def __init__(
        self,
        delta: float,
        tolerance: float | None = None,
        include_end: bool = False,
        n_points: int | None = None,
        tolerance_factor: float | None = None,
        lam: float | None = None,
    ) -> None:
        if tolerance is not None and tolerance_factor is not None:
            raise ValueError(
                f"spatial sampling: give tolerance ({tolerance}) or tolerance_factor ({tolerance_factor}), not both"
            )
        self.delta = positive("delta", delta)
        self.tolerance = None if tolerance is None else positive("tolerance", tolerance)
        self.include_end = bool(include_end)
        self.n_points = None if n_points is None else count("n_points", n_points, 2)
        self.tolerance_factor = None if tolerance_factor is None else non_negative("tolerance_factor", tolerance_factor)
        self.lam = None if lam is None else non_negative("lam", lam)
        if self.lam is not None:
            self.name = "ss_pose"

    def __call__(self, demos: DemoSet) -> DemoSet:
        from lfd.sampling import default_tolerance, resample_arc_length, sample_set

        if self.tolerance is not None:
            tolerance = self.tolerance
        elif self.tolerance_factor is not None:
            tolerance = self.delta * self.tolerance_factor
        else:
            tolerance = default_tolerance(self.delta)
        out = sample_set(demos, self.delta, tolerance, self.include_end, lam=self.lam)
        counts = out.lengths
        if self.n_points is not None:
            out = out.map(lambda demo: resample_arc_length(demo, self.n_points), what="arc-length resampling")
        return _with_meta(
            out, demos, name=self.name, delta=[self.delta] * len(demos), tolerance=tolerance, ss_points=counts
        )


class OptimalSpatialResample:
    """Spatial sampling with each demonstration's own optimal step (:func:`lfd.optimal_delta`, paper Sec. III-A).

    Parameters
    ----------
    max_hausdorff : float
        ``d_H*``, the admissible Hausdorff distance between a recording and its samples (data unit).
    tolerance : float
        ``d_H,t``: how close below ``d_H*`` the chosen step must come.
    delta_start : float
        ``delta_1``, first step of the progression ``delta_1 * 2^k``.
    include_end : bool
        Append each recording's last sample.
    n_points : int, optional
        Resample each curve uniformly in arc length to this many points afterwards.
    """

    name = "ss_optimal"
    domain = "arc_length"

    def __init__(
        self,
        max_hausdorff: float,
        tolerance: float,
        delta_start: float,
        include_end: bool = False,
        n_points: int | None = None,
    ) -> None:
        self.max_hausdorff = positive("max_hausdorff", max_hausdorff)
        self.tolerance = positive("tolerance", tolerance)
        self.delta_start = positive("delta_start", delta_start)
        self.include_end = bool(include_end)
        self.n_points = None if n_points is None else count("n_points", n_points, 2)

    def __call__(self, demos: DemoSet) -> DemoSet:
        from lfd.sampling import optimal_delta, resample_arc_length, sample_demo

        found = [
            optimal_delta(demo.t, demo.x, self.max_hausdorff, self.tolerance, self.delta_start, label=demo.label)
            for demo in demos
        ]
        out = demos.replace_demos(
            [sample_demo(demo, result.delta, include_end=self.include_end) for demo, result in zip(demos, found, strict=True)]
        )
        counts = out.lengths
        if self.n_points is not None:
            out = out.map(lambda demo: resample_arc_length(demo, self.n_points), what="arc-length resampling")
        return _with_meta(
            out,
            demos,
            name=self.name,
            delta=[result.delta for result in found],
            hausdorff=[result.hausdorff for result in found],
            history=[[list(step) for step in result.history] for result in found],
            ss_points=counts,
        )
