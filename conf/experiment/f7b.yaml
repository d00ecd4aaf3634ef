# @package _global_
# F7b (paper Fig. 7b, Fig. 4): SS/GMR at delta = 5 mm vs each recording's optimal delta (d_H* = 4 mm)
#   lfd -m experiment=f7b
defaults:
  - override /dataset: autolab
experiment_id: f7b
metrics:
  alignment:
    references: [recordings, own]   # d_H against the recordings; d_DTW also against each pipeline's own SS samples
                                    # (the paper ties its higher d_DTW to the number of SS samples)
runner:
  threads: 1
hydra:
  sweeper:
    params:
      pipeline: ss_gmr,ss_optimal_gmr
