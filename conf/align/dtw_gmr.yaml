# DTW/GMR: every demo DTW-warped onto demo `reference`, then GMR on the DTW phase
defaults:
  - gmr
  - _self_
phase: dtw
