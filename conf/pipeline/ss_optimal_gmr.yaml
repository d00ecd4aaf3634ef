# @package _global_
# SS*/GMR (paper Fig. 7b): each recording's optimal delta (d_H* = 4 mm), GMR on normalized arc length
defaults:
  - override /resample: ss_optimal
  - override /align: gmr_paper
align:
  phase: arc_length
label: SS*/GMR
