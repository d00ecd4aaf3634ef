# @package _global_
# T2 (paper Table II, Fig. 5): synchrony of six barycenter methods on LASA, time vs arc length (delta = 0.02), and
# DTAN with its own objective (align=dtan_variance) as an extra column
#   lfd -m experiment=t2                          # the paper's reading: 26 single-pattern shapes (conf/t2_reading/)
#   lfd -m experiment=t2 t2_reading=all_shapes    # all 30 shapes
#   lfd -m experiment=t2 t2_inputs=common         # one input for every method (200 points in time, or the SS samples)
#   lfd -m experiment=t2 align=dtan_variance align.epochs=150   # the DTAN-own column alone, as scripts/reproduce.py
defaults:
  - /t2_reading: paper
  - override /t2_inputs: paper   # each method's input as the paper's table fits it (conf/t2_inputs/paper.yaml)
  - override /dataset: lasa
experiment_id: t2
runner:
  threads: 1
hydra:
  sweeper:
    params:
      # align first, the longest first: its two jobs (time, ss) start together on the launcher's two workers
      align: dtan_variance,gmr_paper,euclidean,dba,softdtw,dtwgi,dtan
      resample: time,ss
