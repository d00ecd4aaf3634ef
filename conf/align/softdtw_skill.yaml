# The default skill (lfd with no arguments; docs/skill_accuracy.md): the soft-DTW barycenter on 150 points with
# gamma = delta^2 of the spatial sampling, the most accurate method across the benchmark's families (worst ratio to a
# family's best 1.04, within 2x of the noise floor on every family). gamma is in squared data units: (0.02)^2 for
# resample.delta = 0.02; with another delta set align.gamma to its square (resample.delta=0.005 align.gamma=2.5e-5).
defaults:
  - softdtw
  - _self_
gamma: 4.0e-4
n_points: 150
