# the episodes of a LeRobot dataset, one group per task: lfd dataset=lerobot dataset.repo_id=<folder or repo id>
# (a local folder, or a Hub id with root = its local copy; set HF_HUB_OFFLINE=1 to stay off the network)
_target_: lfd.pipeline.LoadLerobot
repo_id: ???
root: null
state_key: observation.state
group_by: task
