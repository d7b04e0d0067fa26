# The horizontal policy of algo=perceive (normalised inputs, a critic with its own LSTM;
# docs/diagnosis.md) in buoyant water, 15 000 episodes, 8 envs, seed 1: shipped in session 7 until
# sweeps/horizontal_buoyant_perceive_envs16.yaml replaced it. Seeds 0-4 of this recipe reach
# 2/85/0/0/40 % in their final evaluations (docs/horizontal.md); not in the chain.
#   python -m wam.run --config-dir sweeps --config-name horizontal_buoyant_perceive_long -m
defaults:
  - paper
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
