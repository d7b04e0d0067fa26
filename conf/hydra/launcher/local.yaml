# Local parallel runs with hydra-joblib-launcher; n_jobs set explicitly for the 2-core machine.
#   python -m wam.run -m hydra/launcher=local obs=wl,w,pos seed=0-4
# (or hydra/launcher=joblib hydra.launcher.n_jobs=2). Use algo.vec_env=dummy algo.n_envs=4 so
# two jobs do not oversubscribe the cores with sub-processes.
defaults:
  - joblib

n_jobs: 2
