# @package _global_
# SS/DTAN (paper Sec. IV-C): spatial sampling at delta = 5 mm (metre data), then DTAN
defaults:
  - override /resample: ss
  - override /align: dtan
resample:
  delta: 0.005
label: SS/DTAN
