# The shipped horizontal policy (issue #14): W+L on the horizontal humanoid in buoyant water with
# algo=perceive (normalised inputs, a critic with its own LSTM; docs/diagnosis.md), 15 000
# episodes, seed 1. Seeds 0-4 of this recipe reach 2/85/0/0/40 % in their final evaluations: two
# seeds in five find the cradle (docs/horizontal.md); the shipped policy is the best one's.
#   python -m wam.run --config-dir sweeps --config-name horizontal_buoyant_perceive_long -m
defaults:
  - config
  - override scenario: horizontal
  - override algo: perceive
  - _self_

experiment: horizontal_buoyant_perceive_long
env:
  water: buoyant

hydra:
  sweeper:
    params:
      seed: "1"
      train.episodes: "15000"
