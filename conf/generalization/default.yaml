# The generalisation grid (python -m wam.evaluate ... protocols=[generalization]).
# Each condition is the paper's test protocol (standard body, waves 25 cm peak to peak, 4 s,
# placement uniform in the 0.40 m square) with the keys given changed; keys are those of a
# training domain (conf/domain/*.yaml: degenerate ranges [v, v] fix a value). `interpolation`
# lies inside the `wide` training ranges but away from the presets; `extrapolation` outside them.
episodes: 100          # closed-loop episodes per condition
control_episodes: 50   # open-loop and shuffled episodes per condition (the first seeds)
conditions:
  i_body:              # between standard and stout
    kind: interpolation
    body: {height: [1.68, 1.68], shoulder_width: [0.43, 0.43], torso_width: [0.36, 0.36],
           torso_depth: [0.26, 0.26], upper_arm_length: [0.29, 0.29],
           forearm_length: [0.26, 0.26], arm_radius: [0.05, 0.05], mass: [82.0, 82.0]}
  i_tilt:              # half the floating tilt
    kind: interpolation
    pitch: [-0.25, -0.25]
    roll: [0.10, 0.10]
  i_yaw:               # turned 8.6 deg
    kind: interpolation
    yaw: [0.15, 0.15]
  i_waves:             # smaller, slower waves (12 cm peak to peak, 5 s)
    kind: interpolation
    amplitude: [0.06, 0.06]
    period: [5.0, 5.0]
  i_drift:             # a current carries the person 8 cm
    kind: interpolation
    drift_prob: 1.0
    drift_distance: [0.08, 0.08]
  i_high:              # shoulders 3 cm higher
    kind: interpolation
    dz: [0.03, 0.03]
  e_small:             # smaller than any trained body
    kind: extrapolation
    body: {height: [1.42, 1.42], shoulder_width: [0.31, 0.31], torso_width: [0.22, 0.22],
           torso_depth: [0.14, 0.14], upper_arm_length: [0.24, 0.24],
           forearm_length: [0.21, 0.21], arm_radius: [0.03, 0.03], mass: [45.0, 45.0]}
  e_large:             # larger than any trained body
    kind: extrapolation
    body: {height: [2.08, 2.08], shoulder_width: [0.54, 0.54], torso_width: [0.48, 0.48],
           torso_depth: [0.36, 0.36], upper_arm_length: [0.37, 0.37],
           forearm_length: [0.33, 0.33], arm_radius: [0.065, 0.065], mass: [120.0, 120.0]}
  e_low_arms:          # arms hanging lower (abduction 0.95 rad; trained 1.10-1.40)
    kind: extrapolation
    body: {arm_abduction: [0.95, 0.95]}
  e_high:              # shoulders 9 cm higher
    kind: extrapolation
    dz: [0.09, 0.09]
  e_low:               # shoulders 9 cm lower
    kind: extrapolation
    dz: [-0.09, -0.09]
  e_far:               # 30 cm farther from the robot (trained square: +-25 cm)
    kind: extrapolation
    offset: [0.30, 0.0]
  e_tilt:              # leaning back 37 deg, rolled 14 deg
    kind: extrapolation
    pitch: [-0.65, -0.65]
    roll: [0.25, 0.25]
  e_yaw:               # turned 23 deg
    kind: extrapolation
    yaw: [0.40, 0.40]
  e_drift:             # a current carries the person 20 cm
    kind: extrapolation
    drift_prob: 1.0
    drift_distance: [0.20, 0.20]
  e_fast_waves:        # 2.5 s period
    kind: extrapolation
    period: [2.5, 2.5]
  e_big_waves:         # 34 cm peak to peak
    kind: extrapolation
    amplitude: [0.17, 0.17]
