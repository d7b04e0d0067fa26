# The shipped horizontal policy (issue #14): W+L on the horizontal humanoid in buoyant water with
# algo=perceive (normalised inputs, a critic with its own LSTM; docs/diagnosis.md) and 16
# parallel envs per update instead of 8, 15 000 episodes, seed 2. With 8 envs seeds 0-4 reached
# 2/85/0/0/40 % in their final evaluations; with 16, seeds 2 and 3 (0 % each with 8) reach 99 and
# 87 % (docs/horizontal.md); the shipped policy is the better one's.
#   python -m wam.run --config-dir sweeps --config-name horizontal_buoyant_perceive_envs16 -m
defaults:
  - paper
  - override scenario: horizontal
  - override algo: perceive
  - _self_

experiment: horizontal_buoyant_perceive_envs16
env:
  water: buoyant
algo:
  n_envs: 16

hydra:
  sweeper:
    params:
      seed: "2"
      train.episodes: "15000"
