# Fig. 6 / the observation ablation: W+L, W and P, 5 seeds each, 2000 episodes (15 runs).
#   python -m wam.run --config-dir sweeps --config-name ablation -m
defaults:
  - config
  - _self_

experiment: ablation

hydra:
  sweeper:
    params:
      obs: wl,w,pos
      seed: 0-4
