# The submitit code path of hydra/launcher=slurm, exercised on one machine
# (pip install -e '.[slurm]'):
#   python -m wam.run -m hydra/launcher=slurm_local algo.vec_env=dummy seed=0-2
# submitit starts every job as its own process (as sbatch starts them on a cluster), all at
# once; a job's stdout/stderr and pickled result go to ${hydra.sweep.dir}/.submitit/<job id>/,
# the runs themselves to runs/<experiment>/... as with any launcher. Use algo.vec_env=dummy
# (and few algo.n_envs) so that concurrent jobs do not oversubscribe the cores.
# (Named slurm_local, not submitit_local: a file of the plugin's own name cannot extend it.)
defaults:
  - submitit_local

timeout_min: 60
cpus_per_task: 1
