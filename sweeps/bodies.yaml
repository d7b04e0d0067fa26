# Table II, body generalisation: the shipped paper-protocol W+L policy (upright-paper-wl,
# reports/policies.json) on the standard, slim and stout bodies, 5 batches x 100 episodes each.
#   python -m wam.evaluate --config-dir sweeps --config-name bodies
#   python -m wam.evaluate --config-dir sweeps --config-name bodies run_dir=runs/recipe  # your runs
defaults:
  - evaluate
  - _self_

run_dir: upright-paper-wl
protocols: [success]
