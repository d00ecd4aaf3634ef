"""Online LfD: spatial sampling of live streams (:mod:`lfd.online.stream`), the phase of a stream along a skill
(:mod:`lfd.online.phase`) and a LeRobot policy fed the environment state at run time (:mod:`lfd.online.environment`;
the state itself is :class:`lfd.lerobot.RuntimeEnvironmentState`)."""

from lfd.online.phase import PhaseEstimator
from lfd.online.stream import PoseStream, SpatialStream

__all__ = ["PhaseEstimator", "PoseStream", "SpatialStream"]
