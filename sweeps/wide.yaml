# The observation ablation where representations can differ: W+L, W and P, 5 seeds each,
# trained on the `wide` domain (conf/domain/wide.yaml) with algo=perceive, 3000 episodes.
# Seeds outermost, so that a partial sweep covers every representation.
#   python -m wam.run --config-dir sweeps --config-name wide -m
defaults:
  - paper
  - override domain: wide
  - override algo: perceive
  - _self_

experiment: wide
train:
  episodes: 3000
domain:
  square: 0.50   # conf/domain/wide.yaml's, which conf/paper.yaml's `square: null` would override

hydra:
  sweeper:
    params:
      seed: 0-4
      obs: wl,w,pos
