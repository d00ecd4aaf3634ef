# Slurm via submitit (pip install 'lfd[slurm]'): lfd -m experiment=t2 hydra/launcher=slurm
defaults:
  - submitit_slurm
timeout_min: 60
cpus_per_task: 2
mem_gb: 8
tasks_per_node: 1
nodes: 1
array_parallelism: 64
