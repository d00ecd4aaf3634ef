# soft-DTW barycenter (Cuturi & Blondel 2017); the paper does not give gamma
_target_: lfd.align.SoftDTW
gamma: 1.0
n_points: null
max_iter: 50
tol: 0.001
