# The default for -m: joblib worker processes on this machine, two jobs at once (one per core here)
defaults:
  - joblib
n_jobs: 2
