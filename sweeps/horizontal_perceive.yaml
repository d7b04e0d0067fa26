# The horizontal scenario with the anchor weld and algo=perceive (normalised inputs, a critic
# with its own LSTM; docs/diagnosis.md), otherwise as sweeps/horizontal.yaml.
#   python -m wam.run --config-dir sweeps --config-name horizontal_perceive -m
defaults:
  - paper
  - override scenario: horizontal
  - override algo: perceive
  - _self_

experiment: horizontal_perceive

hydra:
  sweeper:
    params:
      seed: "0"
      train.episodes: "3000"
