# The horizontal scenario in buoyant water with algo=perceive (normalised inputs, a critic with
# its own LSTM; docs/diagnosis.md), otherwise as sweeps/horizontal_buoyant.yaml.
#   python -m wam.run --config-dir sweeps --config-name horizontal_buoyant_perceive -m
defaults:
  - paper
  - override scenario: horizontal
  - override algo: perceive
  - _self_

experiment: horizontal_buoyant_perceive
env:
  water: buoyant

hydra:
  sweeper:
    params:
      seed: "0"
      train.episodes: "3000"
