"""Re-parametrization of demonstrations: spatial sampling (arc length), optimal step, uniform resampling."""

from lfd.sampling._kernel import default_tolerance
from lfd.sampling.delta import OptimalDelta, optimal_delta, sampling_error
from lfd.sampling.pose import (
    PoseSamples,
    pose_arc_length,
    pose_distance,
    pose_spatial_sampling,
    pose_spatial_sampling_batch,
    rotation_angle,
)
from lfd.sampling.resample import arc_length, resample_arc_length, resample_time
from lfd.sampling.sets import sample_demo, sample_set
from lfd.sampling.spatial import SpatialSamples, spatial_sampling, spatial_sampling_batch

__all__ = [
    "OptimalDelta",
    "PoseSamples",
    "SpatialSamples",
    "arc_length",
    "default_tolerance",
    "optimal_delta",
    "pose_arc_length",
    "pose_distance",
    "pose_spatial_sampling",
    "pose_spatial_sampling_batch",
    "resample_arc_length",
    "resample_time",
    "rotation_angle",
    "sample_demo",
    "sample_set",
    "sampling_error",
    "spatial_sampling",
    "spatial_sampling_batch",
]
