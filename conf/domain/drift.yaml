# The paper's protocol plus a mid-episode drift in every episode: a current carries the person
# 10-15 cm in a random horizontal direction over 1 s, after the arm move of a random step 2-6. Used to
# diagnose whether the learner uses its observations (a blind motion cannot follow the drift).
name: drift
drift_prob: 1.0
drift_distance: [0.10, 0.15]  # m
drift_duration: 1.0           # s
drift_steps: [2, 6]           # env steps (0-based)
