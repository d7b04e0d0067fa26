# The floating test taken apart (docs/recipe.md, "Floating: what loses it"): the paper's upright
# test with one of floating's two changes at a time, and both. Floating is the person tilted
# (pitch -0.45, roll 0.15 rad) with no waves; which of the two loses it?
#   python -m wam.evaluate "run_dir='runs/recipe_noise'" "protocols=[generalization]" generalization=floating_parts
episodes: 100
control_episodes: 0
conditions:
  still:               # no waves, upright
    kind: interpolation
    amplitude: [0.0, 0.0]
  tilt_waves:          # floating's tilt, in the paper's waves
    kind: interpolation
    pitch: [-0.45, -0.45]
    roll: [0.15, 0.15]
  tilt_still:          # both: floating's tilt, no waves
    kind: interpolation
    amplitude: [0.0, 0.0]
    pitch: [-0.45, -0.45]
    roll: [0.15, 0.15]
