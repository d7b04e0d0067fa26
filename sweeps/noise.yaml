# Fig. 8, perception noise: sigma 0, 0.1, 0.2, 0.3 m on the standard body, 100 episodes each, of
# the shipped paper-protocol W+L policy (upright-paper-wl, reports/policies.json).
#   python -m wam.evaluate --config-dir sweeps --config-name noise
#   python -m wam.evaluate --config-dir sweeps --config-name noise run_dir=runs/recipe  # your runs
defaults:
  - evaluate
  - _self_

run_dir: upright-paper-wl
protocols: [noise]
