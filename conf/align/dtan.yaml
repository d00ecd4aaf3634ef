# DTAN (Shapira Weber et al. 2019): CPA warps predicted by a small conv net; barycenter = mean of the warped demos.
# These are the authors' SS/DTAN script's settings (50 epochs, lr 1e-3, loss MSE(output, input)), which reproduce the
# paper's Table II, where DTAN scores as EUC in every cell (near-identity warps). The real DTAN objective:
#   lfd align=dtan align.loss=variance align.epochs=500
_target_: lfd.align.DTAN
n_points: 150
n_cells: 16
zero_boundary: true
n_recurrences: 1
epochs: 50
lr: 0.001
loss: mse_input       # the authors' script's loss (keeps warps near identity); "variance": the DTAN objective
length_scale: 0.1
prior_variance: 100.0
bernstein_prep: false
parameter: auto
device: cpu
seed: 0
progress: false
