# python -m wam.evaluate "run_dir='runs/ablation/upright-standard-wl-sigma0.0/seed=0'"
# (quote a path containing '=' for Hydra's parser)
# run_dir may be one run or a folder of runs (every run with summary.json is evaluated).
run_dir: null
protocols: [success, floating, noise, pictures]
batches: 5
episodes: 100
sigmas: [0.0, 0.1, 0.2, 0.3]
n_envs: 8

defaults:
  - evaluate_schema
  - generalization: default
  - _self_
  - override hydra/job_logging: stdout
  - override hydra/hydra_logging: none

hydra:
  output_subdir: null
  run:
    dir: .
