# the recordings as they are (time domain)
_target_: lfd.pipeline.NoResample
