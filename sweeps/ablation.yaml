# The paper's protocol: Fig. 6 / the observation ablation, W+L, W and P, 5 seeds each, 2000
# episodes (15 runs), with the paper's choices (conf/paper.yaml; the defaults are the recipe):
# algo=fast, the paper's 0.40 m square (domain=paper), the Delaunay graph of every step.
#   python -m wam.run --config-dir sweeps --config-name ablation -m
defaults:
  - paper
  - _self_

experiment: ablation

hydra:
  sweeper:
    params:
      obs: wl,w,pos
      seed: 0-4
