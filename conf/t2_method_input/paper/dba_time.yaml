# @package _global_
# t2_inputs=paper, DBA in time: the 1000 recorded samples of each LASA demo (uniform in time, so resampling to 1000
# points returns them); on 200 points its snCSD is 0.951 against the paper's 0.927
resample:
  n_points: 1000
