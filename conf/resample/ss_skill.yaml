# spatial sampling for the default skill (lfd with no arguments): as resample=ss, and the last recorded point kept,
# so that the barycenter reaches the goal (without it the last step, up to delta, is missing: a closed loop stays open)
defaults:
  - ss
  - _self_
include_end: true
