# Closed loop (issue 21): stock LeRobot ACT trained on the group's SS demos re-timed with their own timing, with one
# phase variable in observation.environment_state, rolled out from every demo's start with the state computed at run
# time; d_H to the truth and the own demo, success rate, and the baselines (barycenter, demos, demo to demo)
policy:
  _target_: lfd.pipeline.policy.PolicyRollout
  phase: arc_length   # arc_length (s / S) or time (t / T): the only difference between the arms
  fps: 30
  steps: 300          # ACT training steps
  batch_size: 16
  seed: 0             # lerobot's training seed (experiment=policy: the data's seed)
  tolerance: 0.01     # success radius around the goal, data unit (m)
  rollout_factor: 1.25
  threads: 1
  act: null           # ACT options over lfd.pipeline.policy.ACT_OPTIONS
