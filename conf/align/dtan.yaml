# DTAN (Shapira Weber et al. 2019): CPA warps predicted by a small conv net; barycenter = mean of the warped demos
_target_: lfd.align.DTAN
n_points: 150
n_cells: 16
zero_boundary: true
n_recurrences: 1
epochs: 500
lr: 0.001
loss: variance        # the real DTAN objective; "mse_input" is the authors' script's loss (keeps warps near identity)
length_scale: 0.1
prior_variance: 100.0
bernstein_prep: false
parameter: auto
device: cpu
seed: 0
progress: false
