# The shipped horizontal recipe (horizontal_buoyant_perceive_envs16: buoyant water,
# algo=perceive, 16 envs, 15 000 episodes) on seeds 0-4 (issue #28), run once, its compact
# results committed in reports/runs/horizontal_seeds (the chain keeps the shipped seed 2 alone):
#   python -m wam.run --config-dir sweeps --config-name horizontal_seeds -m
defaults:
  - horizontal_buoyant_perceive_envs16
  - _self_

experiment: horizontal_seeds

hydra:
  sweeper:
    params:
      seed: "0-4"
      train.episodes: "15000"
