# @package _global_
# F7b (paper Fig. 7b, Fig. 4): SS/GMR at delta = 5 mm vs each recording's optimal delta (d_H* = 4 mm)
#   lfd -m experiment=f7b
defaults:
  - override /dataset: autolab
experiment_id: f7b
runner:
  threads: 1
hydra:
  sweeper:
    params:
      pipeline: ss_gmr,ss_optimal_gmr
