# GMM/GMR barycenter (Calinon 2007); phase auto = arc length after SS, else normalized time
_target_: lfd.align.GMR
phase: auto
reference: 0
n_components: 5
n_points: 150
max_iter: 150
weight_concentration_prior: 0.01
covariance_type: full
init_params: kmeans
random_state: 0
