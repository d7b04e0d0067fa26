# Fig. 8, perception noise: sigma 0, 0.1, 0.2, 0.3 m on the standard body, 100 episodes each.
#   python -m wam.evaluate --config-dir sweeps --config-name noise
defaults:
  - evaluate
  - _self_

run_dir: runs/ablation/upright-standard-wl-sigma0.0/seed=0
protocols: [noise]
