# Wide randomisation for the generalisation experiments (upright scenario). Each range is
# [low, high], sampled uniformly per episode; units in the comments. Reasons:
# - body: covers the presets (slim, standard, stout: height 1.60-1.90 m, shoulders 0.38-0.46 m,
#   torso 0.27-0.40 x 0.18-0.30 m, upper arm 0.28-0.33 m, forearm 0.25-0.29 m, arm radius
#   0.040-0.055 m, 65-95 kg) with a margin of about one preset step beyond them on each side; the
#   arm abduction (1.25 rad in every preset: arms spread as in water) varies by +-0.15 rad.
# - placement: a 0.50 m square (paper 0.40 m) and the shoulders +-5 cm up and down.
# - yaw +-15 deg about the vertical; tilt: pitch from 0.05 (leaning forwards a little) to -0.50
#   rad (leaning back 29 deg, beyond the floating test's 26 deg), roll +-0.20 rad (floating: 0.15).
# - waves: half peak-to-peak 0-0.14 m (0 to 28 cm peak to peak; paper 25 cm), period 3-6 s
#   (paper 4 s).
# - drift: in half of the episodes a current carries the person 0-15 cm in a random horizontal
#   direction over 1 s, after the arm move of a random step 2-6 of the 10 — an event no
#   blind motion can anticipate.
# The grid's extrapolation conditions (conf/generalization/) lie outside these ranges.
name: wide
body:
  height: [1.50, 2.00]          # m
  shoulder_width: [0.34, 0.50]  # m
  torso_width: [0.24, 0.44]     # m (clipped to shoulder_width + 0.15)
  torso_depth: [0.16, 0.33]     # m
  upper_arm_length: [0.26, 0.35]  # m
  forearm_length: [0.23, 0.31]  # m
  arm_radius: [0.035, 0.060]    # m
  arm_abduction: [1.10, 1.40]   # rad
  mass: [55.0, 105.0]           # kg
square: 0.50                    # m
dz: [-0.05, 0.05]               # m
yaw: [-0.26, 0.26]              # rad
pitch: [-0.50, 0.05]            # rad
roll: [-0.20, 0.20]             # rad
amplitude: [0.0, 0.14]          # m (half peak-to-peak)
period: [3.0, 6.0]              # s
drift_prob: 0.5
drift_distance: [0.0, 0.15]     # m
drift_duration: 1.0             # s
drift_steps: [2, 6]             # env steps (0-based) after whose arm move the drift comes
# curriculum: fraction of train.episodes over which every range widens linearly from the paper's
# protocol (difficulty 0) to the ranges above (difficulty 1); 0 = none. E.g. domain.curriculum=0.5.
curriculum: 0.0
