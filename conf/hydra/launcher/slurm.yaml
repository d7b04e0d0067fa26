# Cluster runs through hydra-submitit-launcher (pip install -e '.[slurm]'):
#   python -m wam.run -m hydra/launcher=slurm hydra.launcher.partition=cpu obs=wl,w,pos seed=0-4
defaults:
  - submitit_slurm

timeout_min: 120
cpus_per_task: 8
mem_gb: 8
nodes: 1
tasks_per_node: 1
