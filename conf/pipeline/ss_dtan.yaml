# @package _global_
# SS/DTAN (paper Sec. IV-C), as the authors' script: spatial sampling at delta = 5 mm (metre data), each curve put on
# 150 points uniform in arc length, a 15-function Bernstein fit, then DTAN (conf/align/dtan.yaml: 50 epochs, MSE to
# the input). The 150 points also clear the localization net's receptive field (53 samples; AutoLab symbol 17 gives
# 43-50 SS samples at 5 mm).
defaults:
  - override /resample: ss
  - override /align: dtan
resample:
  delta: 0.005
  n_points: 150
align:
  bernstein_prep: true
label: SS/DTAN
