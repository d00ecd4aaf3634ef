# @package _global_
# SS/GMR (paper Sec. IV-C), as the authors' ss_gmr.py: spatial sampling at delta = 5 mm (metre data) with
# gamma = delta * 1e-2 (resample=ss_authors), GMR on normalized arc length
defaults:
  - override /resample: ss_authors
  - override /align: gmr_paper
resample:
  delta: 0.005
align:
  phase: arc_length
label: SS/GMR
