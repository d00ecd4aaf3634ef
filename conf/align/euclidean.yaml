# EUC: pointwise mean on a common grid
_target_: lfd.align.Euclidean
n_points: null
