"""Online LfD: spatial sampling of live streams (:mod:`lfd.online.stream`)."""

from lfd.online.stream import PoseStream, SpatialStream

__all__ = ["PoseStream", "SpatialStream"]
