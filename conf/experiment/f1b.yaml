# @package _global_
# F1b (paper Fig. 1b): GMR barycenter error against the TRUE path as the number of demos D grows (synthetic)
#   lfd -m experiment=f1b
defaults:
  - override /dataset: synthetic
experiment_id: f1b
runner:
  threads: 1
hydra:
  sweeper:
    params:
      pipeline: time_gmr,ss_gmr
      dataset.n_demos: 1,2,3,4,6,9
