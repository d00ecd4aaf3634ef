# @package _global_
# Is a skill easier to imitate with arc length as the phase variable than with time? (issue 21) ACT on synthetic
# co-manipulation demos, the two arms on the same frames, over 5 seeds (data and training), closed loop; the same
# computation as benchmarks/bench_policy_rollout.py, whose docs/policy.md gives the verdict
#   lfd -m experiment=policy
defaults:
  - override /dataset: synthetic
  - override /resample: ss
  - override /align: gmr
  - override /metrics: policy
experiment_id: policy
dataset:
  n_sets: 1
  n_demos: 6
  path: letter_s
  n_samples: 2000
  noise: 1.0e-03
resample:
  delta: 0.004        # m
metrics:
  policy:
    seed: ${dataset.seed}
runner:
  threads: 1
hydra:
  sweeper:
    params:
      dataset.seed: 0,1,2,3,4
      metrics.policy.phase: arc_length,time
