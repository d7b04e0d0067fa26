# python -m wam.transport run_dir=upright-paper-wl task=drag    # a shipped policy by name
# python -m wam.transport run_dir=horizontal-paper-wl-seed2 task=cradle water=buoyant
# run_dir may be a shipped policy's name (reports/policies.json), one run or a folder of runs.
# Hold a bobbing humanoid with the trained policy, release it, then transport it (see
# wam/transport_protocol.py): drag = robot slides 1 m back through the water, lift = robot
# torso rises 0.15 m with the person on a seat under normal gravity, cradle = torso rises 0.15 m
# with a person floating on their back in buoyant water (wam/sim/transport_scene.py).
run_dir: null
task: drag
bodies: [standard, slim, stout]
episodes: 50
# lift only: share of its weight the person carries on its own legs while being helped up
# (0.5 = the lower bound of "moderate assistance" on the FIM scale; 0 = a limp person of full
# weight, which Baxter's effort limits cannot lift). Recorded in transport.csv's self_support.
lift_self_support: 0.5
# lift only: share of the weight compensated on top (a probe of what the arms can carry);
# lift_self_support + lift_gravcomp <= 1.
lift_gravcomp: 0.0
# lift only, with hold_keeping: share of the hold's pressing the arms keep after release
# (0 = frozen at the measured angles, 1 = the policy's last targets); keeps friction.
lift_squeeze: 0.25
# true: at release the arms hold where they are (targets = measured joint angles, a
# hold-keeping controller); false: they keep the policy's last targets, which lie inside the
# body and push a released, weightless person up and out.
hold_keeping: true
# the water model of the hold and the transport (wam/sim/water.py): null = the run's env.water,
# anchor or buoyant; task=cradle (lift a person floating on their back out of the water) needs
# buoyant
water: null
# render frames of the first held and the first not-held episode of the episode list (bodies in
# order) into eval/<stem>_frames.png, the rule and reasons in <stem>_frames.json; stem =
# transport_drag, transport_lift (default self-support), transport_lift-full (self-support 0)
# or transport_lift-ss<percent> (any other share); the displacement plot is eval/<stem>.png
frames: true
# record the first body's first episode (hold, release, transport) as eval/videos/<stem>.mp4
# and a looping .gif (wam/video.py; needs the video extra and offscreen OpenGL)
video: false

defaults:
  - transport_schema
  - _self_
  - override hydra/job_logging: stdout
  - override hydra/hydra_logging: none

hydra:
  output_subdir: null
  run:
    dir: .
