# run upright-standard-wl-sigma0.0-87c9cc33: identity = the SHA-256 of this config without seed, experiment, runs_root, train.progress (wam/runs/identity.py)
# overrides: obs=wl seed=0 domain.square=0.5 algo=perceive experiment=diag_paper_square50_perceive runs_root=/work/runs10 train.progress=False
# differs from the defaults: algo.name=perceive algo.obs_norm=data algo.critic=separate
#   domain.square=0.5
scenario:
  name: upright
body:
  name: standard
  height: null
  shoulder_width: null
  torso_width: null
  torso_depth: null
  upper_arm_length: null
  forearm_length: null
  arm_radius: null
  arm_abduction: null
  mass: null
obs:
  name: wl
motion:
  name: waves
  amplitude: 0.125
  period: 4.0
  tilt_pitch: -0.45
  tilt_roll: 0.15
algo:
  name: perceive
  n_envs: 8
  n_steps: 20
  batch_size: 80
  n_epochs: 10
  learning_rate: 0.0003
  gamma: 0.99
  gae_lambda: 0.95
  clip_range: 0.2
  ent_coef: 0.01
  vf_coef: 0.5
  max_grad_norm: 0.5
  initial_std: 0.3679
  lstm_hidden_size: 128
  vec_env: subproc
  lr_schedule: linear
  obs_norm: data
  critic: separate
  memory: lstm
train:
  episodes: 2000
  checkpoint_every: 200
  eval_every: 10
  eval_episodes: 1
  final_eval_episodes: 100
  progress: false
  torch_threads: 1
noise:
  sigma: 0.0
env:
  max_steps: 10
  action_scale: 0.5
  beta1: 5.0
  beta2: 1.0
  linking_ref: 1.5
  controller_max_time: 2.0
  laplacian_graph: step
  water: anchor
  action: delta
domain:
  name: paper
  body:
    height: null
    shoulder_width: null
    torso_width: null
    torso_depth: null
    upper_arm_length: null
    forearm_length: null
    arm_radius: null
    arm_abduction: null
    mass: null
  square: 0.5
  offset: null
  dz: null
  yaw: null
  roll: null
  pitch: null
  amplitude: null
  period: null
  drift_prob: 0.0
  drift_distance:
  - 0.0
  - 0.0
  drift_duration: 1.0
  drift_steps:
  - 2
  - 6
  curriculum: 0.0
experiment: diag_paper_square50_perceive
runs_root: /work/runs10
seed: 0
