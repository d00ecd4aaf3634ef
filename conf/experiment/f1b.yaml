# @package _global_
# F1b (paper Fig. 1b): GMR barycenter error against the TRUE path as the number of demos D grows (synthetic), over
# 6 seeds (one group each). The demos differ in space as well as in time: 1 mm of sensor noise on a 0.1 m path (the
# dataset's default, 1 micrometre, leaves one curve after SS, so D could not matter)
#   lfd -m experiment=f1b
defaults:
  - override /dataset: synthetic
experiment_id: f1b
dataset:
  n_sets: 6        # seeds 0..5
  noise: 0.001     # m, per coordinate and sample
runner:
  threads: 1
hydra:
  sweeper:
    params:
      pipeline: time_gmr,ss_gmr
      dataset.n_demos: 1,2,3,4,5,6,7,8,9
