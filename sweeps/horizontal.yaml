# The horizontal scenario (cradle lift): a W+L policy trained on the horizontal humanoid for
# 3000 episodes (it learns more slowly than the upright one).
#   python -m wam.run --config-dir sweeps --config-name horizontal -m
defaults:
  - paper
  - override scenario: horizontal
  - _self_

experiment: horizontal

hydra:
  sweeper:
    params:
      seed: "0"
      train.episodes: "3000"
