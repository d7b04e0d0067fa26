# One training run of wam (python -m wam.run). Every key is typed by wam.config.Config.
defaults:
  - wam_schema
  - scenario: upright
  - body: standard
  - obs: wl
  - motion: waves
  - algo: fast
  - train: default
  - domain: paper
  - _self_
  - override hydra/sweeper: range
  - override hydra/job_logging: stdout
  - override hydra/hydra_logging: none

experiment: default
runs_root: runs
seed: 0
noise:
  sigma: 0.0

# wam.run writes its own run directory (runs/<experiment>/<run>/seed=<n>) after validating the
# config; Hydra itself writes nothing for single runs and keeps sweep bookkeeping apart.
hydra:
  output_subdir: null
  run:
    dir: .
  sweep:
    dir: ${runs_root}/.sweeps/${experiment}
    subdir: ${hydra.job.num}
  job:
    chdir: false
