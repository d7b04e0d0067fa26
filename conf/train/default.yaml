# Budget in episodes; online evaluation every eval_every episodes (the paper's Fig. 6b: the
# deterministic policy, 10 steps on a dynamic humanoid); final evaluation over 100 episodes.
episodes: 2000
checkpoint_every: 200
eval_every: 10
eval_episodes: 1
final_eval_episodes: 100
progress: true
