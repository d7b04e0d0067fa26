<!--
  Rethink Baxter, simplified capsule model written for this project from the
  published numbers restated in the project's Baxter fact sheet
  (baxter_kinematics.md: chain §2b, limits §2a, inertia §2c, capsules §3,
  poses §4, curve points §7). No third-party model files are used.

  Conventions: metres, radians, kg. World: floor at z = 0, x forward, y to the
  robot's left. The torso body "base" sits at (0, 0, 0.93) as in the Gazebo
  simulation (robot on its pedestal). Every arm body is mount-aligned
  ("flattened" chain): joint axes are given on the joints, not by body frames.
  Only the hand body is rotated, so that its z axis points out of the flange
  like the URDF hand frame.
-->
<mujoco model="baxter">
  <compiler angle="radian" autolimits="true"/>
  <option timestep="0.004" integrator="implicitfast"/>

  <visual>
    <headlight ambient="0.35 0.35 0.35" diffuse="0.5 0.5 0.5" specular="0.1 0.1 0.1"/>
    <rgba haze="0.15 0.25 0.35 1"/>
  </visual>

  <asset>
    <texture name="skybox" type="skybox" builtin="gradient" rgb1="0.55 0.65 0.75" rgb2="0.1 0.12 0.15"
             width="256" height="256"/>
    <texture name="floor_grid" type="2d" builtin="checker" rgb1="0.80 0.80 0.78" rgb2="0.72 0.72 0.70"
             width="256" height="256"/>
    <material name="floor" texture="floor_grid" texrepeat="8 8" reflectance="0.05"/>
    <material name="baxter_red" rgba="0.72 0.10 0.10 1" specular="0.3" shininess="0.4"/>
    <material name="baxter_dark" rgba="0.16 0.16 0.18 1" specular="0.3" shininess="0.3"/>
    <material name="baxter_grey" rgba="0.55 0.56 0.58 1" specular="0.3" shininess="0.3"/>
    <material name="baxter_torso" rgba="0.28 0.29 0.31 1" specular="0.2"/>
    <material name="baxter_pedestal" rgba="0.22 0.22 0.24 1" specular="0.1"/>
    <material name="baxter_head" rgba="0.62 0.63 0.66 1" specular="0.3"/>
    <material name="curve_site" rgba="1.0 0.85 0.1 1"/>
  </asset>

  <default>
    <default class="baxter">
      <joint type="hinge" damping="0.7" armature="0.01" solreflimit="0.008 1"
             solimplimit="0.99 0.999 0.001"/>
      <geom type="capsule" size="0.06" material="baxter_red" condim="3"/>
      <site type="sphere" size="0.015" group="3" material="curve_site"/>
      <position dampratio="1"/>
      <default class="joint_drum">
        <geom material="baxter_dark"/>
      </default>
      <!-- Per-joint defaults: axis (flattened frame), range (fact sheet §2a),
           position gain, effort limit (URDF HEAD) and ctrlrange = joint range. -->
      <default class="s0">
        <joint axis="0 0 1" range="-1.70168 1.70168"/>
        <position kp="1000" forcerange="-50 50" ctrlrange="-1.70168 1.70168"/>
      </default>
      <default class="s1">
        <joint axis="0 1 0" range="-2.147 1.047"/>
        <position kp="3000" forcerange="-100 100" ctrlrange="-2.147 1.047"/>
      </default>
      <default class="e0">
        <joint axis="1 0 0" range="-3.05418 3.05418"/>
        <position kp="1000" forcerange="-50 50" ctrlrange="-3.05418 3.05418"/>
      </default>
      <default class="e1">
        <joint axis="0 1 0" range="-0.05 2.618"/>
        <position kp="1500" forcerange="-50 50" ctrlrange="-0.05 2.618"/>
      </default>
      <default class="w0">
        <joint axis="1 0 0" range="-3.059 3.059"/>
        <position kp="300" forcerange="-15 15" ctrlrange="-3.059 3.059"/>
      </default>
      <default class="w1">
        <joint axis="0 1 0" range="-1.5708 2.094"/>
        <position kp="300" forcerange="-15 15" ctrlrange="-1.5708 2.094"/>
      </default>
      <default class="w2">
        <joint axis="1 0 0" range="-3.059 3.059"/>
        <position kp="100" forcerange="-15 15" ctrlrange="-3.059 3.059"/>
      </default>
    </default>
  </default>

  <worldbody>
    <light name="key" pos="1.5 -1.5 3.5" dir="-0.4 0.4 -1" directional="true" diffuse="0.6 0.6 0.6"
           castshadow="true"/>
    <geom name="floor" type="plane" size="0 0 0.05" material="floor"/>

    <!-- Pedestal: the old URDF collision box (0.92 x 0.83 x 0.30, centred at
         (-0.04, 0, -0.775) in the torso frame), plus a column up to the torso. -->
    <geom name="pedestal" type="box" pos="-0.04 0 0.155" size="0.46 0.415 0.15" material="baxter_pedestal"/>
    <geom name="pedestal_column" type="box" pos="-0.04 0 0.4425" size="0.1 0.1 0.1375" material="baxter_pedestal"/>

    <camera name="front" pos="2.55 -1.5 2.05" xyaxes="0.5905 0.8070 0 -0.3207 0.2347 0.9177"/>
    <camera name="side" pos="0.55 -3.3 1.4" xyaxes="1 0 0 0 0.1203 0.9927"/>

    <body name="base" pos="0 0 0.93">
      <inertial pos="0 0 0" mass="35.336" diaginertia="1.85 1.85 0.68"/>
      <!-- Torso: 0.30 x 0.30 box, centred behind the arm mounts, z in [-0.35, 0.35]. -->
      <geom name="torso" type="box" pos="-0.04 0 0" size="0.15 0.15 0.35" material="baxter_torso"/>
      <!-- Head: two r = 0.22 spheres (§1). They collide: >= 0.13 m clear of the
           arms at the zero, spawn and untuck poses. -->
      <geom name="head_r" type="sphere" size="0.22" pos="0.04 -0.04 0.75" material="baxter_head"/>
      <geom name="head_l" type="sphere" size="0.22" pos="0.04 0.04 0.75" material="baxter_head"/>

      <!-- ===================== right arm ===================== -->
      <body name="right_arm_mount" pos="0.024645 -0.219645 0.118588" axisangle="0 0 1 -0.7854" gravcomp="1">
        <body name="right_upper_shoulder" pos="0.055695 0 0.011038" childclass="baxter" gravcomp="1">
          <inertial pos="0.01783 0.00086 0.19127" mass="5.70044" diaginertia="0.0471 0.0377 0.0360"/>
          <joint name="right_s0" class="s0"/>
          <geom name="right_upper_shoulder" fromto="0 0 0.06 0 0 0.2122"/>
          <site name="right_curve0"/>
          <body name="right_lower_shoulder" pos="0.069 0 0.27035" gravcomp="1">
            <inertial pos="0.06845 -0.00529 -0.00269" mass="3.22698" diaginertia="0.0118 0.0208 0.0279"/>
            <joint name="right_s1" class="s1"/>
            <geom name="right_lower_shoulder" class="joint_drum" fromto="0 -0.06 0 0 0.06 0"/>
            <site name="right_curve1"/>
            <body name="right_upper_elbow" pos="0.102 0 0" gravcomp="1">
              <inertial pos="0.18086 0.00132 0.00276" mass="4.31272" diaginertia="0.0125 0.0284 0.0266"/>
              <joint name="right_e0" class="e0"/>
              <geom name="right_upper_elbow" fromto="-0.047 0 0 0.218 0 0"/>
              <site name="right_curve2"/>
              <body name="right_lower_elbow" pos="0.26242 0 -0.069" gravcomp="1">
                <inertial pos="0.02611 -0.01117 -0.00159" mass="2.07206" diaginertia="0.0071 0.0093 0.0132"/>
                <joint name="right_e1" class="e1"/>
                <geom name="right_lower_elbow" class="joint_drum" fromto="0 -0.01 0 0 0.01 0"/>
                <site name="right_curve3"/>
                <body name="right_upper_forearm" pos="0.10359 0 0" gravcomp="1">
                  <inertial pos="0.13952 0.0046 0.00168" mass="2.24665" diaginertia="0.0038 0.0168 0.0167"/>
                  <joint name="right_w0" class="w0"/>
                  <geom name="right_upper_forearm" fromto="-0.028 0 0 0.196 0 0"/>
                  <site name="right_curve4"/>
                  <body name="right_lower_forearm" pos="0.2707 0 -0.010" gravcomp="1">
                    <inertial pos="0.06041 0.006 -0.00697" mass="1.60979" diaginertia="0.0039 0.0055 0.0070"/>
                    <joint name="right_w1" class="w1"/>
                    <geom name="right_lower_forearm" class="joint_drum" fromto="0 -0.01 0 0 0.01 0"/>
                    <site name="right_curve5"/>
                    <body name="right_wrist" pos="0.115975 0 0" gravcomp="1">
                      <inertial pos="0.01855 0.00125 -0.00198" mass="0.35093" diaginertia="0.00031 0.00027 0.00025"/>
                      <joint name="right_w2" class="w2"/>
                      <geom name="right_wrist" class="joint_drum" fromto="-0.0225 0 0 0.0225 0 0"/>
                      <site name="right_curve6"/>
                      <!-- Hand = tool flange; z out of the flange (hand x = mount -z). -->
                      <body name="right_hand" pos="0.11355 0 0" quat="0.70710678 0 0.70710678 0" gravcomp="1">
                        <inertial pos="0.01093 0.00042 -0.01532" mass="0.19125" diaginertia="0.0002 0.0002 0.0002"/>
                        <geom name="right_hand" size="0.04" fromto="0 0 -0.0464 0 0 0" material="baxter_grey"/>
                        <site name="right_curve7"/>
                      </body>
                    </body>
                  </body>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>

      <!-- ===================== left arm (same chain, mirrored mount) ===================== -->
      <body name="left_arm_mount" pos="0.024645 0.219645 0.118588" axisangle="0 0 1 0.7854" gravcomp="1">
        <body name="left_upper_shoulder" pos="0.055695 0 0.011038" childclass="baxter" gravcomp="1">
          <inertial pos="0.01783 0.00086 0.19127" mass="5.70044" diaginertia="0.0471 0.0377 0.0360"/>
          <joint name="left_s0" class="s0"/>
          <geom name="left_upper_shoulder" fromto="0 0 0.06 0 0 0.2122"/>
          <site name="left_curve0"/>
          <body name="left_lower_shoulder" pos="0.069 0 0.27035" gravcomp="1">
            <inertial pos="0.06845 -0.00529 -0.00269" mass="3.22698" diaginertia="0.0118 0.0208 0.0279"/>
            <joint name="left_s1" class="s1"/>
            <geom name="left_lower_shoulder" class="joint_drum" fromto="0 -0.06 0 0 0.06 0"/>
            <site name="left_curve1"/>
            <body name="left_upper_elbow" pos="0.102 0 0" gravcomp="1">
              <inertial pos="0.18086 0.00132 0.00276" mass="4.31272" diaginertia="0.0125 0.0284 0.0266"/>
              <joint name="left_e0" class="e0"/>
              <geom name="left_upper_elbow" fromto="-0.047 0 0 0.218 0 0"/>
              <site name="left_curve2"/>
              <body name="left_lower_elbow" pos="0.26242 0 -0.069" gravcomp="1">
                <inertial pos="0.02611 -0.01117 -0.00159" mass="2.07206" diaginertia="0.0071 0.0093 0.0132"/>
                <joint name="left_e1" class="e1"/>
                <geom name="left_lower_elbow" class="joint_drum" fromto="0 -0.01 0 0 0.01 0"/>
                <site name="left_curve3"/>
                <body name="left_upper_forearm" pos="0.10359 0 0" gravcomp="1">
                  <inertial pos="0.13952 0.0046 0.00168" mass="2.24665" diaginertia="0.0038 0.0168 0.0167"/>
                  <joint name="left_w0" class="w0"/>
                  <geom name="left_upper_forearm" fromto="-0.028 0 0 0.196 0 0"/>
                  <site name="left_curve4"/>
                  <body name="left_lower_forearm" pos="0.2707 0 -0.010" gravcomp="1">
                    <inertial pos="0.06041 0.006 -0.00697" mass="1.60979" diaginertia="0.0039 0.0055 0.0070"/>
                    <joint name="left_w1" class="w1"/>
                    <geom name="left_lower_forearm" class="joint_drum" fromto="0 -0.01 0 0 0.01 0"/>
                    <site name="left_curve5"/>
                    <body name="left_wrist" pos="0.115975 0 0" gravcomp="1">
                      <inertial pos="0.01855 0.00125 -0.00198" mass="0.35093" diaginertia="0.00031 0.00027 0.00025"/>
                      <joint name="left_w2" class="w2"/>
                      <geom name="left_wrist" class="joint_drum" fromto="-0.0225 0 0 0.0225 0 0"/>
                      <site name="left_curve6"/>
                      <body name="left_hand" pos="0.11355 0 0" quat="0.70710678 0 0.70710678 0" gravcomp="1">
                        <inertial pos="0.01093 0.00042 -0.01532" mass="0.19125" diaginertia="0.0002 0.0002 0.0002"/>
                        <geom name="left_hand" size="0.04" fromto="0 0 -0.0464 0 0 0" material="baxter_grey"/>
                        <site name="left_curve7"/>
                      </body>
                    </body>
                  </body>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>

  <contact>
    <exclude body1="right_upper_shoulder" body2="right_upper_elbow"/>
    <exclude body1="base" body2="right_upper_shoulder"/>
    <exclude body1="base" body2="right_lower_shoulder"/>
    <exclude body1="left_upper_shoulder" body2="left_upper_elbow"/>
    <exclude body1="base" body2="left_upper_shoulder"/>
    <exclude body1="base" body2="left_lower_shoulder"/>
  </contact>

  <actuator>
    <position name="right_s0" joint="right_s0" class="s0"/>
    <position name="right_s1" joint="right_s1" class="s1"/>
    <position name="right_e0" joint="right_e0" class="e0"/>
    <position name="right_e1" joint="right_e1" class="e1"/>
    <position name="right_w0" joint="right_w0" class="w0"/>
    <position name="right_w1" joint="right_w1" class="w1"/>
    <position name="right_w2" joint="right_w2" class="w2"/>
    <position name="left_s0" joint="left_s0" class="s0"/>
    <position name="left_s1" joint="left_s1" class="s1"/>
    <position name="left_e0" joint="left_e0" class="e0"/>
    <position name="left_e1" joint="left_e1" class="e1"/>
    <position name="left_w0" joint="left_w0" class="w0"/>
    <position name="left_w1" joint="left_w1" class="w1"/>
    <position name="left_w2" joint="left_w2" class="w2"/>
  </actuator>

  <keyframe>
    <key name="spawn"
         qpos="-0.272659 1.047 -0.00123203 0.49262 -0.0806423 -0.0620532 0.0265941
               0.192483 1.047 0.000806359 0.491094 -0.178079 -0.0610333 -0.0124707"
         ctrl="-0.272659 1.047 -0.00123203 0.49262 -0.0806423 -0.0620532 0.0265941
               0.192483 1.047 0.000806359 0.491094 -0.178079 -0.0610333 -0.0124707"/>
    <key name="untuck"
         qpos="0.08 -1.0 1.19 1.94 -0.67 1.03 0.50
               -0.08 -1.0 -1.19 1.94 0.67 1.03 -0.50"
         ctrl="0.08 -1.0 1.19 1.94 -0.67 1.03 0.50
               -0.08 -1.0 -1.19 1.94 0.67 1.03 -0.50"/>
  </keyframe>
</mujoco>
