# A tiny budget for end-to-end checks.
episodes: 32
checkpoint_every: 16
eval_every: 16
eval_episodes: 1
final_eval_episodes: 8
progress: false
