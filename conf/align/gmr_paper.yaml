# GMM/GMR in the paper's settings (the authors' ss_gmr.py, dtw_gmr.py; lfd.align.gmr.PAPER): scikit-learn's
# BayesianGaussianMixture with at most 5 components and weight_concentration_prior 0.01 (the Dirichlet prior prunes
# components, so n_components is an upper bound), no endpoint correction. Every reproduction of the paper uses it
# (conf/pipeline/*_gmr.yaml, experiment=t2, quick); rows name it "gmr", as the paper's tables do.
_target_: lfd.align.GMR
phase: auto
reference: 0
n_components: 5
n_points: 150
mixture: bayesian
keep_endpoints: false
max_iter: 150
weight_concentration_prior: 0.01
covariance_type: full
init_params: kmeans
random_state: 0
