# @package _global_
# T3 (paper Table III, Fig. 8a): d_H and d_DTW of TIME/GMR, DTW/GMR, SS/GMR, SS/DTAN on AutoLab
#   lfd -m experiment=t3
defaults:
  - override /dataset: autolab
experiment_id: t3
metrics:
  alignment:
    references: [recordings, ss, own]   # every pipeline against the raw recordings and against their SS samples
                                        # (the same sets: the fair comparison); own: each pipeline against its own
                                        # processed set (the paper's reading of Table III)
    ss_delta: 0.005                # the paper's T3 step (m)
    ss_tolerance_factor: 0.01      # gamma = delta * 1e-2, as the authors' T3 scripts
runner:
  threads: 1
hydra:
  sweeper:
    params:
      pipeline: dtw_gmr,time_gmr,ss_dtan_variance,ss_gmr,ss_dtan   # the longest first (two workers)
