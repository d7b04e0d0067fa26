# python -m wam.evaluate run_dir=upright-paper-wl       # a shipped policy (reports/policies.json)
# python -m wam.evaluate run_dir=runs/recipe            # every complete run below a folder
# python -m wam.evaluate "run_dir='reports/runs/ablation/upright-standard-wl-sigma0.0-b8f3df94/seed=0'"
# (quote a path containing '=' for Hydra's parser)
# run_dir may be a shipped policy's name, one run or a folder of runs (every run with
# summary.json is evaluated).
run_dir: null
protocols: [success, floating, noise, pictures]
batches: 5
episodes: 100
sigmas: [0.0, 0.1, 0.2, 0.3]
n_envs: 8
# how the n_envs envs run (the same numbers either way): subproc, one process each (a lone
# evaluation uses both cores); dummy, all in this process (less CPU per episode: the chain's
# choice when it runs evaluations side by side, wam.reproduce --jobs)
vec_env: subproc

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
