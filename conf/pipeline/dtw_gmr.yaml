# @package _global_
# DTW/GMR (paper Sec. IV-C): every recording DTW-warped onto reference demo, then GMR
defaults:
  - override /resample: none
  - override /align: dtw_gmr
label: DTW/GMR
