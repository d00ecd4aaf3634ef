# GMM/GMR barycenter (Calinon 2007); phase auto = arc length after SS, else normalized time. A plain Gaussian mixture:
# n_components is the number fitted (at most the set's rows [phase, x]), or "auto": the count of least BIC among
# lfd.align.gmr.AUTO_COMPONENTS. keep_endpoints: the barycenter starts and ends at the demos' mean start and goal.
# The authors' mixture (Bayesian, 5 components at most, Dirichlet prior 0.01) is align=gmr_paper.
#   lfd align=gmr align.n_components=15
_target_: lfd.align.GMR
phase: auto
reference: 0
n_components: auto
n_points: 150
mixture: gaussian
keep_endpoints: true
max_iter: 150
weight_concentration_prior: null
covariance_type: full
init_params: kmeans
random_state: 0
