# @package _global_
# F6a (paper Fig. 6a): DTW/GMR d_H and d_DTW for each choice of reference demo
#   lfd -m experiment=f6a
defaults:
  - override /dataset: autolab
  - override /pipeline: dtw_gmr
experiment_id: f6a
runner:
  threads: 1
hydra:
  sweeper:
    params:
      align.reference: 0,1,2,3,4,5
