# The shipped horizontal policy (issue #14): W+L on the horizontal humanoid in buoyant water,
# 15 000 episodes. Five times the 3000 of `horizontal_buoyant` lifts it from 0 % to ~50 %
# (docs/horizontal.md); 40 000 episodes did worse (the learning rate decays over the budget).
#   python -m wam.run --config-dir sweeps --config-name horizontal_buoyant_long -m
defaults:
  - paper
  - override scenario: horizontal
  - _self_

experiment: horizontal_buoyant_long
env:
  water: buoyant

hydra:
  sweeper:
    params:
      seed: "0"
      train.episodes: "15000"
