# synthetic co-manipulation: a known path replayed with random timing laws, pauses and noise (truth known)
_target_: lfd.pipeline.LoadSynthetic
n_sets: 6
n_demos: 6
seed: 0
path: figure8
n_samples: 2000
pause_fraction: 0.3
speed_variation: 0.5
noise: 1.0e-06
