# The horizontal scenario in buoyant water (wam/sim/water.py): the same W+L policy and budget as
# sweeps/horizontal.yaml, the person floating by buoyancy instead of welded to the wave; with
# algo=fast (the paper network) and algo=perceive (normalised inputs, separate critic).
#   python -m wam.run --config-dir sweeps --config-name horizontal_buoyant -m
defaults:
  - config
  - override scenario: horizontal
  - _self_

experiment: horizontal_buoyant
env:
  water: buoyant

hydra:
  sweeper:
    params:
      seed: "0"
      train.episodes: "3000"
      algo: fast,perceive
