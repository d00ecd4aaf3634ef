# DTW-GI barycenter (Vayer et al. 2020): DBA under per-demo rigid maps
_target_: lfd.align.DTWGI
n_points: null
max_iter: 30
tol: 1.0e-05
max_rounds: 20
reflections: false
