"""The pipeline: stages (load, resample, align, metrics) chained by a runner over every group; no algorithm lives here.

Stages are plain classes built from plain parameters; Hydra builds them from ``conf/`` through :func:`instantiate`
(the one place that turns a ``_target_`` into an object), and :class:`Pipeline` runs them.
"""

from lfd._lazy import lazy_exports

# each stage loads with its module on first use
__getattr__, __dir__, __all__ = lazy_exports(__name__, {
    "lfd.pipeline.instantiate": ["TargetNotAllowed", "instantiate"],
    "lfd.pipeline.load": ["LoadAutolab", "LoadLasa", "LoadLerobot", "LoadRecordings", "LoadRosbag", "LoadSynthetic"],
    "lfd.pipeline.measure": ["AlignmentMetrics", "OrientationMetrics", "RunTimes"],
    "lfd.pipeline.resample": ["NoResample", "OptimalSpatialResample", "SpatialResample", "TimeResample"],
    "lfd.pipeline.runner": ["GroupResult", "OutputExists", "Pipeline", "ResumeMismatch", "refuse_existing_run"],
})
