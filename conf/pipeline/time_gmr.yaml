# @package _global_
# TIME/GMR (paper Sec. IV-C): the recordings as they are, GMR on normalized time
defaults:
  - override /resample: none
  - override /align: gmr_paper
align:
  phase: time
label: TIME/GMR
