# The floating humanoid (fixed, tilted, Fig. 7f): the standard-trained W+L policy, same protocol.
#   python -m wam.evaluate --config-dir sweeps --config-name floating
defaults:
  - evaluate
  - _self_

run_dir: runs/ablation/upright-standard-wl-sigma0.0/seed=0
protocols: [floating]
