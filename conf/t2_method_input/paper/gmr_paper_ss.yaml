# @package _global_
# t2_inputs=paper, GMR in arc length: the GMM is fitted on each SS curve resampled to 1000 points uniform in arc
# length (the SS samples alone: H 1.240, snCSD 0.965 against the paper's 1.228, 0.975)
resample:
  n_points: 1000
