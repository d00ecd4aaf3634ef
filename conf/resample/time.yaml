# uniform in normalized time: the time-domain baseline
_target_: lfd.pipeline.TimeResample
n_points: 200
