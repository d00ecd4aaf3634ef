# @package _global_
# SS/GMR on pose demos: pose spatial sampling (delta = 5 mm, lam = 0.1 m/rad), GMR on normalized pose arc length
# with the orientations in the tangent space at their mean rotation
defaults:
  - override /resample: ss_pose
  - override /align: gmr_paper
align:
  phase: arc_length
label: SS/GMR
