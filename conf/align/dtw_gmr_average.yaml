# DTW/GMR, reference-averaging variant (not the authors'): each demo carried onto demo `reference`'s index (mean of
# the samples matched to each reference sample), GMR on the normalized reference index
defaults:
  - gmr_paper
  - _self_
phase: dtw_average
