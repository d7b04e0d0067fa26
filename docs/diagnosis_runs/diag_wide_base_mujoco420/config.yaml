# run upright-standard-wl-sigma0.0-80a50337: identity = the SHA-256 of this config without seed, experiment, runs_root, train.progress (wam/runs/identity.py)
# overrides: seed=0 obs=wl runs_root=/work/wt_chain/runs train.progress=False
# differs from the defaults: algo.name=perceive algo.obs_norm=data algo.critic=separate
#   train.episodes=3000 domain.name=wide domain.body.height=[1.5,2.0]
#   domain.body.shoulder_width=[0.34,0.5] domain.body.torso_width=[0.24,0.44]
#   domain.body.torso_depth=[0.16,0.33] domain.body.upper_arm_length=[0.26,0.35]
#   domain.body.forearm_length=[0.23,0.31] domain.body.arm_radius=[0.035,0.06]
#   domain.body.arm_abduction=[1.1,1.4] domain.body.mass=[55.0,105.0] domain.square=0.5
#   domain.dz=[-0.05,0.05] domain.yaw=[-0.26,0.26] domain.roll=[-0.2,0.2] domain.pitch=[-0.5,0.05]
#   domain.amplitude=[0.0,0.14] domain.period=[3.0,6.0] domain.drift_prob=0.5
#   domain.drift_distance=[0.0,0.15]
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
  episodes: 3000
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
  name: wide
  body:
    height:
    - 1.5
    - 2.0
    shoulder_width:
    - 0.34
    - 0.5
    torso_width:
    - 0.24
    - 0.44
    torso_depth:
    - 0.16
    - 0.33
    upper_arm_length:
    - 0.26
    - 0.35
    forearm_length:
    - 0.23
    - 0.31
    arm_radius:
    - 0.035
    - 0.06
    arm_abduction:
    - 1.1
    - 1.4
    mass:
    - 55.0
    - 105.0
  square: 0.5
  offset: null
  dz:
  - -0.05
  - 0.05
  yaw:
  - -0.26
  - 0.26
  roll:
  - -0.2
  - 0.2
  pitch:
  - -0.5
  - 0.05
  amplitude:
  - 0.0
  - 0.14
  period:
  - 3.0
  - 6.0
  drift_prob: 0.5
  drift_distance:
  - 0.0
  - 0.15
  drift_duration: 1.0
  drift_steps:
  - 2
  - 6
  curriculum: 0.0
experiment: wide
runs_root: /work/wt_chain/runs
seed: 0
