# @package _global_
# A short real comparison on four LASA shapes (about a minute): time vs arc length for GMR and DBA
#   lfd -m experiment=quick && lfd-report multirun/<date>/<time>
defaults:
  - override /dataset: lasa
experiment_id: quick
dataset:
  shapes: [Angle, CShape, GShape, Sshape]
runner:
  threads: 1
hydra:
  sweeper:
    params:
      resample: time,ss
      align: gmr_paper,dba   # GMR in the paper's settings
