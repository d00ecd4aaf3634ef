# @package _global_
# T3 on synthetic co-manipulation data: the same four pipelines, with errors against the TRUE path
#   lfd -m experiment=t3_synthetic
defaults:
  - override /dataset: synthetic
experiment_id: t3_synthetic
runner:
  threads: 1
hydra:
  sweeper:
    params:
      pipeline: time_gmr,dtw_gmr,ss_gmr,ss_dtan
