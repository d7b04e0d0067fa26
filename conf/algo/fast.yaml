# Tuned for a 2-core machine: 8 parallel envs, two 10-step episodes per env per rollout.
name: fast
n_envs: 8
n_steps: 20
batch_size: 80
n_epochs: 10
learning_rate: 3.0e-4
initial_std: 0.3679
