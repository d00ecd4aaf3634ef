# spatial sampling (arc length), one step for all demos; delta in the data's unit (unit box for LASA)
_target_: lfd.pipeline.SpatialResample
delta: 0.02
tolerance: null    # null: delta * 1e-3
include_end: false
n_points: null     # null: keep the SS samples (ragged)
