"""Metrics stages: what a run records about each group, one flat dict per group (a row of ``metrics.csv``).

A metrics stage is a callable ``stage(alignment, demos) -> dict``; ``demos`` is the set the aligner saw
(after resampling) and ``alignment`` its :class:`~lfd.align.Alignment`, or None in a run without an align stage.

References
----------
M. Müller, "Dynamic Time Warping", in *Information Retrieval for Music and Motion*, Springer, 2007 (DTW);
H. Sakoe and S. Chiba, "Dynamic programming algorithm optimization for spoken word recognition", IEEE TASSP 1978
(cDTW); S. Salvador and P. Chan, "Toward accurate dynamic time warping in linear time and space", IDA 2007 (FastDTW).
"""

from __future__ import annotations

import time
import warnings
from collections.abc import Callable, Sequence

import numpy as np

from lfd._arguments import count, positive
from lfd.demos import DemoSet

__all__ = ["AlignmentMetrics", "OrientationMetrics", "REFERENCES", "RunTimes", "fastdtw_compiled", "processed_set"]

#: The reference sets d_H and d_DTW can be scored against: the recordings as loaded and their spatial samples (the
#: same for every pipeline), and each pipeline's own processed set (:func:`processed_set`, the paper's Table III).
REFERENCES = ("recordings", "ss", "own")


def processed_set(alignment, demos: DemoSet) -> DemoSet:
    """The set a pipeline built its barycenter from: the reference of the paper's reading of Table III (``own``).

    - DTAN (SS/DTAN): the warped demos, ``alignment.aligned``, whose mean is the barycenter (the authors'
      ss_dtan.py plots ``aligned_trajectories``, the net's output, as the black "aligned demonstrated trajectories"
      of the paper's Fig. 8e, as dtw_gmr.py plots the DTW-carried demos; with the script's loss, MSE to the input,
      the warps stay at the identity and these are the 150 Bernstein-smoothed points to ~1e-5 m);
    - GMR with a DTW phase (DTW/GMR): each demo carried by its DTW path onto the reference demo, as the GMM saw it
      (phase ``"dtw"``: the demo's sample at every step of the path, one row per path pair; ``"dtw_average"``: the
      mean of the samples matched to each reference sample);
    - otherwise the demos as the aligner saw them (the recordings for TIME/GMR, the SS samples for SS/GMR).

    These are the black curves of the paper's Fig. 8 ("the aligned demonstrated trajectories", Sec. IV-C) in the
    authors' time_gmr.py, dtw_gmr.py, ss_gmr.py and ss_dtan.py; the scripts compute no metric, so that d_H and d_DTW
    were scored against these curves is the reading that fits Table III's pattern, not a line of their code.

    Parameters
    ----------
    alignment : Alignment
        The aligner's output on ``demos``.
    demos : DemoSet
        The demos as given to the aligner.

    Returns
    -------
    DemoSet
        One demo per input demo; only the positions ``x`` (n_i, n_dims) are meaningful (times are 0..1).
    """
    from lfd.align._grid import warp_onto

    learned = alignment.learned
    if alignment.method == "dtan":
        curves = list(alignment.aligned)
    elif learned.get("paths") is not None and learned.get("phase") in ("dtw", "dtw_average"):
        paths = [np.asarray(path, dtype=np.intp) for path in learned["paths"]]  # pairs (reference index, demo index)
        if learned["phase"] == "dtw":
            curves = [demo.x[path[:, 1]] for demo, path in zip(demos, paths, strict=True)]
        else:
            size = int(max(path[:, 0].max() for path in paths)) + 1
            curves = [warp_onto(path, demo.x, size) for demo, path in zip(demos, paths, strict=True)]
    else:
        return demos
    return DemoSet.from_arrays(curves, name=f"{demos.name} (processed)")


class AlignmentMetrics:
    """Synchrony and geometry of an alignment (:func:`lfd.metrics.alignment_metrics`), ground truth where known.

    The row holds each metric's mean over the demos and, in the column ``per_demo`` (JSON, metric -> list), every
    demo's own value, so that tables take mean +- std over all (group, demo) values (the paper's Table II) and box
    plots have one point per demonstration. Every pipeline's barycenter is scored against the same reference sets:
    the recordings as loaded (``recordings``) and, when ``ss_delta`` is set, their spatial samples (``ss``); and, with
    ``own``, against the pipeline's own processed set (:func:`processed_set`: the paper's reading of Table III, in
    which d_DTW, a sum over the DTW path, shrinks with the number of samples the pipeline kept).

    Parameters
    ----------
    names : list of str, optional
        Keep only these metrics (all when omitted).
    against : {"demos", "aligned"}
        What the synchrony metrics compare with the barycenter: each demo on its own normalized parameter (the
        reading that fits the paper's Table II) or the method's aligned copies.
    n_points : int, optional
        Length both are resampled to first (1000: the paper's T2 scale); None keeps their lengths.
    references : list of {"recordings", "ss", "own"}
        The reference sets for d_H and d_DTW (columns ``hausdorff_<set>``, ``dtw_<set>`` in root form,
        ``dtw_squared_<set>``).
    ss_delta : float, optional
        Step of the ``ss`` reference set (data unit; the paper's T3: 5 mm); needed when ``references`` has ``ss``.
    ss_tolerance_factor : float, optional
        Its match tolerance gamma as a fraction of ``ss_delta``; 1e-3 (lfd's default) when omitted (the authors' T3
        scripts: 1e-2).
    """

    name = "alignment"

    def __init__(
        self,
        names: Sequence[str] | None = None,
        against: str = "demos",
        n_points: int | None = 1000,
        references: Sequence[str] = ("recordings",),
        ss_delta: float | None = None,
        ss_tolerance_factor: float | None = None,
    ) -> None:
        self.names = None if names is None else [str(name) for name in names]
        self.against = str(against)
        self.n_points = None if n_points is None else count("n_points", n_points, 2)
        self.references = [str(name) for name in references]
        self.ss_delta = None if ss_delta is None else positive("ss_delta", ss_delta)
        self.ss_tolerance_factor = None if ss_tolerance_factor is None else float(ss_tolerance_factor)
        unknown = sorted(set(self.references) - set(REFERENCES))
        if unknown:
            raise ValueError(f"metrics: unknown reference set(s) {unknown}; choose from {list(REFERENCES)}")
        if "ss" in self.references and self.ss_delta is None:
            raise ValueError("metrics: the 'ss' reference set needs ss_delta (the spatial sampling step)")

    def reference_sets(self, demos: DemoSet, alignment=None) -> dict[str, DemoSet]:
        """The reference sets of a group: its recordings as loaded, their spatial samples, and (given the
        ``alignment``) the pipeline's own processed set."""
        from lfd.sampling import sample_set

        recordings = demos.meta.get("recordings", demos)
        sets = {"recordings": recordings}
        if "ss" in self.references:
            tolerance = None if self.ss_tolerance_factor is None else self.ss_delta * self.ss_tolerance_factor
            sets["ss"] = sample_set(recordings, self.ss_delta, tolerance)
        if "own" in self.references:
            if alignment is None:
                raise ValueError("metrics: the 'own' reference set needs the alignment")
            sets["own"] = processed_set(alignment, demos)
        return {name: sets[name] for name in self.references}

    def __call__(self, alignment, demos: DemoSet) -> dict[str, float | str]:
        import json

        from lfd.metrics import alignment_metrics

        if alignment is None:
            raise ValueError("alignment metrics need an align stage")
        values = alignment_metrics(alignment, demos, truth=demos.truth, against=self.against, n_points=self.n_points,
                                   references=self.reference_sets(demos, alignment), per_demo=True)
        if self.names is not None:
            values = {key: values[key] for key in self.names if key in values}
        per_demo = {key: np.asarray(value) for key, value in values.items() if np.ndim(value) == 1}
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", RuntimeWarning)  # a metric NaN for every demo stays NaN
            means = {key: float(np.nanmean(value)) if np.ndim(value) == 1 else float(value)
                     for key, value in values.items()}
        row: dict[str, float | str] = {
            **means,
            "per_demo": json.dumps({key: [None if not np.isfinite(v) else float(v) for v in value]
                                    for key, value in per_demo.items()}),
            # how the synchrony columns were computed, for the report
            "synchrony_against": self.against,
            "synchrony_points": float("nan") if self.n_points is None else float(self.n_points),
        }
        warps = alignment.learned.get("warps")
        if warps is not None and np.ndim(warps) == 2:  # DTAN: how far its warps moved from the identity
            identity = np.linspace(0.0, 1.0, np.shape(warps)[1])
            row["warp_deviation"] = float(np.abs(np.asarray(warps, dtype=float) - identity).max())
        return row


class OrientationMetrics:
    """Orientation errors of a pose alignment (:func:`lfd.metrics.orientation.orientation_metrics`), truth where known.

    Parameters
    ----------
    lam : float
        Length per radian (data unit / rad) of the pose distance in the pose DTW scores.
    """

    name = "orientation"

    def __init__(self, lam: float) -> None:
        self.lam = float(lam)

    def __call__(self, alignment, demos: DemoSet) -> dict[str, float]:
        from lfd.metrics.orientation import orientation_metrics

        if alignment is None:
            raise ValueError("orientation metrics need an align stage")
        return orientation_metrics(alignment, demos, self.lam)


def _seconds(function: Callable[[], object], min_total: float) -> float:
    """Mean wall time of ``function`` in seconds, repeated until ``min_total`` seconds have passed (at least once)."""
    runs, start = 0, time.perf_counter()
    while True:
        function()
        runs += 1
        elapsed = time.perf_counter() - start
        if elapsed >= min_total:
            return elapsed / runs


def fastdtw_compiled() -> bool:
    """Whether the ``fastdtw`` package's C extension is installed (it is built only when Cython is present at install).

    pip builds fastdtw's sdist in an isolated environment without Cython, and the C++ file shipped in it (from Cython
    0.29.6) does not compile on Python 3.12, so a plain ``pip install fastdtw`` gives the pure-Python path. Building
    it compiled: ``pip install cython && pip install --no-build-isolation --no-binary fastdtw --force-reinstall
    --no-deps fastdtw``.
    """
    try:
        from fastdtw import _fastdtw  # noqa: F401
    except ImportError:
        return False
    return True


class RunTimes:
    """Run time per trajectory of DTW, cDTW, FastDTW and spatial sampling, measured side by side (paper Table I).

    Each demonstration ``i`` is warped against demonstration ``i + 1`` (cyclically) by the DTW variants and spatially
    sampled on its own; every method runs once on a coarse copy first, so compilation is not timed. The methods:

    - ``dtw``: full DTW, ``dtaidistance``'s compiled C (``dtw.distance_fast``, the ``dtw_ndim`` form for several
      coordinates), the whole N x M matrix;
    - ``cdtw``: the same kernel with a Sakoe-Chiba band (``window`` = radius + 1, i.e. ``|i - j| <= radius`` beside
      the diagonal, widened by the length difference), so its cost grows with N x band;
    - ``fastdtw``: the ``fastdtw`` package, compiled when its C extension is installed (:func:`fastdtw_compiled`, in
      the row as ``fastdtw_compiled``), else its pure-Python path;
    - ``ss_<delta>``: lfd's compiled spatial sampling; ``ss_python_<delta>``: Algorithm 1 transcribed in plain
      Python (:func:`lfd.sampling.reference.python_spatial_sampling`), the form the paper timed.

    Parameters
    ----------
    deltas : list of float
        Spatial sampling steps to time (data unit), e.g. ``[0.001, 0.01]`` m; gamma is lfd's default, delta * 1e-3.
    band : float
        Sakoe-Chiba radius of cDTW as a fraction of the longer series.
    fastdtw_radius : int
        FastDTW's radius.
    min_seconds : float
        Each timing repeats its call until this long has passed, and reports the mean.
    dims : list of int, optional
        Coordinates to use, the same for every method (the paper's Sec. IV-A analyses 1-D signals: ``[0]``); all
        when omitted.
    """

    name = "runtime"

    def __init__(
        self,
        deltas: Sequence[float] = (0.001, 0.01),
        band: float = 0.1,
        fastdtw_radius: int = 1,
        min_seconds: float = 0.05,
        dims: Sequence[int] | None = None,
    ) -> None:
        self.deltas = [float(delta) for delta in deltas]
        self.band = float(band)
        self.fastdtw_radius = int(fastdtw_radius)
        self.min_seconds = float(min_seconds)
        self.dims = None if dims is None else [int(dim) for dim in dims]

    def radius(self, n_a: int, n_b: int) -> int:
        """cDTW's Sakoe-Chiba radius in samples for series of ``n_a`` and ``n_b`` samples (at least 1)."""
        return max(1, int(round(self.band * max(n_a, n_b))))

    def methods(self) -> dict[str, Callable]:
        """Name -> ``function(t_a, x_a, x_b)`` for every timed method (``x`` of shape (n, n_dims))."""
        from dtaidistance import dtw, dtw_ndim
        from fastdtw import fastdtw

        from lfd.sampling import default_tolerance, spatial_sampling
        from lfd.sampling.reference import python_spatial_sampling

        def dtai(x_a, x_b, window):
            if x_a.shape[1] == 1:
                return dtw.distance_fast(x_a[:, 0], x_b[:, 0], window=window)
            return dtw_ndim.distance_fast(x_a, x_b, window=window)

        def fast(t_a, x_a, x_b):
            # the compiled path needs writable buffers (a no-op for the stage's own copies)
            x_a, x_b = np.require(x_a, np.float64, ["C", "W"]), np.require(x_b, np.float64, ["C", "W"])
            if x_a.shape[1] == 1:  # 1-D: fastdtw's own |a - b| is the Euclidean distance, 7x faster than scipy's
                return fastdtw(x_a[:, 0], x_b[:, 0], radius=self.fastdtw_radius)
            return fastdtw(x_a, x_b, radius=self.fastdtw_radius, dist=2)  # the 2-norm, in C when compiled

        methods = {
            "dtw": lambda t_a, x_a, x_b: dtai(x_a, x_b, None),
            "cdtw": lambda t_a, x_a, x_b: dtai(x_a, x_b, self.radius(len(x_a), len(x_b)) + 1),
            "fastdtw": fast,
        }
        for delta in self.deltas:
            tolerance = default_tolerance(delta)
            methods[f"ss_{delta:g}"] = lambda t_a, x_a, x_b, d=delta, g=tolerance: spatial_sampling(t_a, x_a, d, g)
        for delta in self.deltas:
            tolerance = default_tolerance(delta)
            methods[f"ss_python_{delta:g}"] = (
                lambda t_a, x_a, x_b, d=delta, g=tolerance: python_spatial_sampling(t_a, x_a, d, g)
            )
        return methods

    def __call__(self, alignment, demos: DemoSet) -> dict[str, float]:
        dims = self.dims if self.dims is not None else list(range(demos.n_dims))
        xs = [np.array(demo.x[:, dims], dtype=np.float64, order="C") for demo in demos]  # writable copies
        ts = [np.array(demo.t, dtype=np.float64) for demo in demos]
        methods = self.methods()
        for function in methods.values():  # compile / warm up on a coarse copy of the whole path
            step_a, step_b = max(1, len(xs[0]) // 200), max(1, len(xs[-1]) // 200)
            function(ts[0][::step_a], np.ascontiguousarray(xs[0][::step_a]), np.ascontiguousarray(xs[-1][::step_b]))
        times: dict[str, list[float]] = {name: [] for name in methods}
        for index in range(len(xs)):
            other = (index + 1) % len(xs)
            for name, function in methods.items():
                times[name].append(
                    _seconds(lambda f=function: f(ts[index], xs[index], xs[other]), self.min_seconds)
                )
        row: dict[str, float] = {}
        base = np.asarray(times["dtw"])
        for name, values in times.items():
            values = np.asarray(values)
            row[f"seconds_{name}"] = float(values.mean())
            row[f"seconds_{name}_std"] = float(values.std())
            row[f"ratio_{name}"] = float((values / base).mean())  # per trajectory, relative to full DTW
        row["samples_mean"] = float(np.mean([len(x) for x in xs]))
        row["signal_dims"] = float(len(dims))
        row["cdtw_band"] = self.band
        row["fastdtw_compiled"] = float(fastdtw_compiled())
        return row
