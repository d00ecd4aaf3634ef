# spatial sampling with each demo's optimal delta (paper Sec. III-A)
_target_: lfd.pipeline.OptimalSpatialResample
max_hausdorff: 0.004   # d_H*, data unit
tolerance: 1.0e-04     # d_H,t
delta_start: 0.0005    # delta_1 of the progression delta_1 * 2^k
include_end: false
n_points: null
