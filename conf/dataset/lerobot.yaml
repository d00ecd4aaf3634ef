# the episodes of a LeRobot dataset (set repo_id and root); runs with HF_HUB_OFFLINE=1 on a local copy
_target_: lfd.pipeline.LoadLerobot
repo_id: ???
root: null
