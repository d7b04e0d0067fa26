# Table II, body generalisation: the standard-trained W+L policy on the standard, slim and stout
# bodies, 5 batches x 100 episodes each.
#   python -m wam.evaluate --config-dir sweeps --config-name bodies
defaults:
  - evaluate
  - _self_

run_dir: runs/ablation/upright-standard-wl-sigma0.0/seed=0
protocols: [success]
