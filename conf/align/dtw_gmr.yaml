# DTW/GMR as the authors' dtw_gmr.py: every demo DTW-warped onto demo `reference`; each path pair (i, j) is one GMM
# row [u, demo[i]], u = linspace(0, 1, len(path)) along that demo's path (nothing averaged), then GMR
defaults:
  - gmr_paper
  - _self_
phase: dtw
