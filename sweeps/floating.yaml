# The floating humanoid (fixed, tilted, Fig. 7f): the shipped paper-protocol W+L policy
# (upright-paper-wl, reports/policies.json), the same protocol as Table II.
#   python -m wam.evaluate --config-dir sweeps --config-name floating
#   python -m wam.evaluate --config-dir sweeps --config-name floating run_dir=runs/recipe  # yours
defaults:
  - evaluate
  - _self_

run_dir: upright-paper-wl
protocols: [floating]
