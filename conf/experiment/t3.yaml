# @package _global_
# T3 (paper Table III, Fig. 8a): d_H and d_DTW of TIME/GMR, DTW/GMR, SS/GMR, SS/DTAN on AutoLab
#   lfd -m experiment=t3
defaults:
  - override /dataset: autolab
experiment_id: t3
runner:
  threads: 1
hydra:
  sweeper:
    params:
      pipeline: time_gmr,dtw_gmr,ss_gmr,ss_dtan
