"""Deploy a trained holding policy on Baxter: joint angles + a person's skeleton → joint targets.

``HoldingController`` rebuilds the training observation from measurements — robot curves by
forward kinematics of the joint angles, humanoid curves from seven skeleton keypoints — runs
the recurrent policy deterministically and returns clipped joint targets. ``python -m
wam.deploy`` serves the same over JSON lines (see ``wam.deploy.__main__``).

Usage::

    from wam.deploy import HoldingController

    ctrl = HoldingController.load("upright-paper-wl")  # a shipped policy, or a run folder
    ctrl.reset()                                  # new episode: clears the LSTM state
    for _ in range(10):                           # one episode = the run's env.max_steps
        q = read_joint_angles()                   # {"right_s0": ..., ..., "left_w2": ...} rad
        skeleton = read_skeleton_in_base_frame()  # {"neck": [x, y, z], ...} metres
        targets = ctrl.step(q, skeleton)          # {"right_s0": ..., ...} rad, within limits
        move_arms_to(targets)                     # and let the move settle, as in training

Keypoints (``wam.sim.humanoid.KEYPOINTS``) are in metres in Baxter's BASE frame (torso
origin, x forward, y to the robot's left, z up; a camera extrinsic calibration maps the sensor
frame there, and the controller adds the torso height itself to reach the simulator's world
frame). Left/right are the PERSON's left/right. Tracker joints to use:

    keypoint        Kinect v2 JointType   Azure Kinect k4abt     MediaPipe Pose (world)
    neck            Neck (2)              NECK (3)               none, see below
    left_shoulder   ShoulderLeft (4)      SHOULDER_LEFT (5)      LEFT_SHOULDER (11)
    right_shoulder  ShoulderRight (8)     SHOULDER_RIGHT (12)    RIGHT_SHOULDER (12)
    left_elbow      ElbowLeft (5)         ELBOW_LEFT (6)         LEFT_ELBOW (13)
    right_elbow     ElbowRight (9)        ELBOW_RIGHT (13)       RIGHT_ELBOW (14)
    left_hip        HipLeft (12)          HIP_LEFT (18)          LEFT_HIP (23)
    right_hip       HipRight (16)         HIP_RIGHT (22)         RIGHT_HIP (24)

MediaPipe has no neck: use the shoulders' midpoint plus 0.10 m along the spine towards the
head, i.e. away from the hips' midpoint (``estimate_neck``). Azure Kinect reports millimetres.
Details and pitfalls: ``wam/deploy/keypoints.md``.
"""

from wam.deploy.controller import (
    BASE_OFFSET,
    JOINT_TOLERANCE,
    BaxterKinematics,
    HoldingController,
    estimate_neck,
    parse_joint_angles,
    parse_skeleton,
)

__all__ = [
    "BASE_OFFSET",
    "JOINT_TOLERANCE",
    "BaxterKinematics",
    "HoldingController",
    "estimate_neck",
    "parse_joint_angles",
    "parse_skeleton",
]
