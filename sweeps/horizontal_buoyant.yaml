# The horizontal scenario in buoyant water (wam/sim/water.py): the same W+L policy, algorithm and
# budget as sweeps/horizontal.yaml, the person floating by buoyancy instead of welded to the wave.
# Beside it: horizontal_buoyant_perceive.yaml (algo=perceive) and horizontal_perceive.yaml (the
# anchor weld, algo=perceive) — the four horizontal runs of the report's water section.
#   python -m wam.run --config-dir sweeps --config-name horizontal_buoyant -m
defaults:
  - paper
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
