# @package _global_
# SS/GMR (paper Sec. IV-C): spatial sampling at delta = 5 mm (metre data), GMR on normalized arc length
defaults:
  - override /resample: ss
  - override /align: gmr
resample:
  delta: 0.005
align:
  phase: arc_length
label: SS/GMR
