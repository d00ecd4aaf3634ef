# DBA (Petitjean 2011)
_target_: lfd.align.DBA
n_points: null
max_iter: 30
tol: 1.0e-05
