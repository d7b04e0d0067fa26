# One training run of wam (python -m wam.run). Every key is typed by wam.config.Config.
# The defaults are the recommended recipe (docs/recipe.md): algo=perceive (standardised
# observations, a critic with its own LSTM), the paper's domain on a 0.50 m training square
# instead of 0.40 m (domain=recipe: the policy meets the test square's edges in training) and
# the tie-free kernel graph under the Laplacian coordinates. The paper's protocol is the preset
# sweeps/ablation.yaml (algo=fast, domain=paper, the per-step Delaunay graph).
defaults:
  - wam_schema
  - scenario: upright
  - body: standard
  - obs: wl
  - motion: waves
  - algo: perceive
  - train: default
  - domain: recipe
  - _self_
  - override hydra/sweeper: range
  - override hydra/job_logging: stdout
  - override hydra/hydra_logging: none

experiment: default
runs_root: runs
seed: 0
noise:
  sigma: 0.0
env:
  laplacian_graph: kernel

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
