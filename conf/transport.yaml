# python -m wam.transport "run_dir='runs/default/upright-standard-wl-sigma0.0/seed=0'" task=drag
# Hold a bobbing humanoid with the trained policy, release it, then transport it (see
# wam/transport.py): drag = robot slides 1 m back through the water, lift = robot torso rises
# 0.15 m with the person on a seat under normal gravity.
run_dir: null
task: drag
bodies: [standard, slim, stout]
episodes: 50
# lift only: fraction of the person's weight still compensated after release (0 = full weight).
lift_gravcomp: 0.0
# true: at release the arms hold where they are (targets = measured joint angles, a
# hold-keeping controller); false: they keep the policy's last targets, which lie inside the
# body and push a released, weightless person up and out.
hold_keeping: true
# render frames of the first body's first episode into eval/transport_<task>_frames.png
frames: true

defaults:
  - _self_
  - override hydra/job_logging: stdout
  - override hydra/hydra_logging: none

hydra:
  output_subdir: null
  run:
    dir: .
