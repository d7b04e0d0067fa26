# The recommended recipe's observation ablation (the defaults of conf/config.yaml): W+L, W and P,
# 5 seeds each, 2000 episodes; the 10-seed W+L claim adds seeds 5-9 to the same config folder:
#   python -m wam.run --config-dir sweeps --config-name recipe -m
#   python -m wam.run --config-dir sweeps --config-name recipe -m obs=wl seed=5-9
defaults:
  - config
  - _self_

experiment: recipe

hydra:
  sweeper:
    params:
      obs: wl,w,pos
      seed: 0-4
