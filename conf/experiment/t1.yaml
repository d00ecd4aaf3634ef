# @package _global_
# T1 (paper Table I): run time per AutoLab trajectory of DTW, cDTW, FastDTW, SS(0.001), SS(0.01), side by side
#   lfd experiment=t1
defaults:
  - override /dataset: autolab
  - override /resample: none
  - override /align: null
  - override /metrics: runtime
experiment_id: t1
label: T1
