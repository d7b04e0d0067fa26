# The paper's protocol: the run config (config.yaml) with the paper's choices where the defaults
# are the recommended recipe: algo=fast, the paper's 0.40 m square (domain=paper) and the
# Delaunay graph of the current points at every step. Every preset of a published paper-protocol
# experiment (sweeps/ablation.yaml, the horizontal presets, ...) builds on it, so its commands
# name the published run folders. A single run: python -m wam.run --config-name paper
defaults:
  - config
  - override algo: fast
  - override domain: paper
  - _self_

env:
  laplacian_graph: step
