# The shipped horizontal policy's budget with the anchor weld (issue #14): W+L on the horizontal
# humanoid, 15 000 episodes, the comparison that chose the water model (docs/horizontal.md).
#   python -m wam.run --config-dir sweeps --config-name horizontal_long -m
defaults:
  - paper
  - override scenario: horizontal
  - _self_

experiment: horizontal_long

hydra:
  sweeper:
    params:
      seed: "0"
      train.episodes: "15000"
