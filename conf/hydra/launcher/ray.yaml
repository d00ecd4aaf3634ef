# Ray (pip install 'lfd[ray]'): lfd -m experiment=t2 hydra/launcher=ray
defaults:
  - ray
ray:
  init:
    address: null    # null: a local Ray; "auto" or "ray://host:10001" for a cluster
  remote:
    num_cpus: 1
