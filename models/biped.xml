<!--
  slipwalk planar biped: the point-footed robot of Shi et al. (Sensors 2021), Table 2 and Fig. 5.

  Generalized coordinates q (nq = nv = 7), in this joint order:
    x      slide along world +x (forward); qpos = world x of the hip point (waist)
    z      slide along world +z (up);      qpos = world z of the hip point (ref = body pos,
           so qpos is the hip height itself, and qpos0 = the standing height below)
    pitch  hinge about +y of the torso (y = x × z points to the robot's left)
    hip_r, knee_r, hip_l, knee_l   hinges about +y
  The floating base is the hip point (paper §3.2: "fixed to the waist"); the torso extends L_b
  up from it, each thigh L_1 down from the hip, each shank L_2 down from the knee, and the point
  foot (a small sphere; site foot_r / foot_l at its centre) is at the shank end.

  Signs (all angles are right-handed rotations about +y, in radians):
    pitch > 0   the torso leans forward (its top moves to +x);
    hip   > 0   the thigh swings backward relative to the torso (hip extension);
    knee  > 0   the shank swings backward relative to the thigh (human-like knee flexion).
  With every angle 0 the robot is a straight vertical line. A link at world angle φ
  (φ = pitch + hip [+ knee]) points along (-sin φ, -cos φ) in the x–z plane.

  Link CoM assumption (the paper gives only masses, inertias and lengths): every link's CoM is
  at mid-length on the link axis — torso 0.076 m above the hip, thigh 0.125 m below the hip,
  shank 0.125 m below the knee. These are the `pos` values of the <inertial> elements below;
  edit them together with controller/src/params/robot.rs (a test fails if the two disagree).
  The Table 2 inertias are taken about the link CoM and about the pitch axis (diaginertia's
  middle entry, y). The planar model uses only that entry; the x and z entries (I_y and I_y/10)
  only satisfy MuJoCo's triangle inequality and play no role in motion about y.

  Physics: timestep 0.5 ms (the controller runs at 2 ms, paper §1; MuJoCo steps 4× per tick),
  Euler integrator, no joint armature, damping or friction loss (so qfrc_bias is exactly the
  rigid-body bias h(q, q̇) of Eq. 12 and mj_fullM exactly D(q)); constraint island discovery
  off (one robot is one island: a step 5.6 -> 5.3 µs on the course, the same trajectories). Actuators are plain torque
  motors, gear 1, limited to ±100 N·m (§4.1). Feet: spheres of radius 1 cm, friction 0.7
  (§4.1), priority 1 so that their friction wins over the terrain's, contact solref 0.002 s
  (stiffer than MuJoCo's 0.02 s default: a stance foot sinks and slides less under the
  whole-body controller's rigid-contact assumption). Collision bits: robot
  geoms have contype 2 / conaffinity 1, so they touch terrain (default contype = conaffinity = 1)
  but never each other; leg links are visual only (the paper's robot is point-footed); the
  torso collides with terrain so that a fall looks like one.
  The legs sit at y = ∓0.05 m for display only; y offsets do not enter the planar dynamics.
  Knee stops: range 0–2.8 rad, as a real knee bends neither backward nor through its thigh.
  The controller keeps the knees within [0.1, 2.6] rad (controller/src/knee_range.rs), so a
  walk does not reach them (the noise-free course and `falls --seeds 256` run the same with
  and without the stops).

  Sensors (what the real robot has, §3.2/§4): jointpos/jointvel of the 4 joints, an IMU at the
  torso centre (site imu: framequat, gyro, accelerometer), a touch sensor per foot (on the foot
  site, a sphere 1.5× the foot radius around the foot).

  This file has no terrain. Scenes include it and add terrain: see models/README.md.
-->
<mujoco model="slipwalk_biped">
  <compiler angle="radian" inertiafromgeom="false" autolimits="true"/>
  <option timestep="0.0005" gravity="0 0 -9.81" integrator="Euler">
    <flag island="disable"/>
  </option>

  <default>
    <joint armature="0" damping="0" frictionloss="0"/>
    <default class="link">
      <geom type="capsule" contype="0" conaffinity="0" rgba="0.35 0.45 0.6 1"/>
    </default>
    <default class="foot">
      <geom type="sphere" contype="2" conaffinity="1" condim="3" priority="1" solref="0.002 1"
            friction="0.7 0.005 0.0001" rgba="0.15 0.15 0.15 1"/>
    </default>
  </default>

  <worldbody>
    <body name="torso" pos="0 0 0.494456">
      <joint name="x" type="slide" axis="1 0 0"/>
      <joint name="z" type="slide" axis="0 0 1" ref="0.494456"/>
      <joint name="pitch" type="hinge" axis="0 1 0"/>
      <!-- m_b, I_b (Table 2); CoM at L_b/2 above the hip (assumption) -->
      <inertial pos="0 0 0.076" mass="2.088" diaginertia="0.0044 0.0044 0.00044"/>
      <geom name="torso" type="capsule" fromto="0 0 0 0 0 0.152" size="0.03"
            contype="2" conaffinity="1" rgba="0.6 0.6 0.65 1"/>
      <site name="imu" pos="0 0 0.076" size="0.01" rgba="1 0.5 0 1"/>
      <camera name="side" mode="trackcom" pos="0 -2 0" xyaxes="1 0 0 0 0 1"/>

      <body name="thigh_r" pos="0 -0.05 0">
        <joint name="hip_r" type="hinge" axis="0 1 0"/>
        <!-- m_1, I_1; CoM at L_1/2 below the hip -->
        <inertial pos="0 0 -0.125" mass="1.064" diaginertia="0.0038 0.0038 0.00038"/>
        <geom class="link" fromto="0 0 0 0 0 -0.25" size="0.015"/>
        <body name="shank_r" pos="0 0 -0.25">
          <joint name="knee_r" type="hinge" axis="0 1 0" range="0 2.8"/>
          <!-- m_2, I_2; CoM at L_2/2 below the knee -->
          <inertial pos="0 0 -0.125" mass="0.329" diaginertia="0.0028 0.0028 0.00028"/>
          <geom class="link" fromto="0 0 0 0 0 -0.25" size="0.012"/>
          <geom name="foot_r" class="foot" pos="0 0 -0.25" size="0.01"/>
          <site name="foot_r" type="sphere" pos="0 0 -0.25" size="0.015" rgba="0 1 0 0.3"/>
        </body>
      </body>

      <body name="thigh_l" pos="0 0.05 0">
        <joint name="hip_l" type="hinge" axis="0 1 0"/>
        <inertial pos="0 0 -0.125" mass="1.064" diaginertia="0.0038 0.0038 0.00038"/>
        <geom class="link" fromto="0 0 0 0 0 -0.25" size="0.015"/>
        <body name="shank_l" pos="0 0 -0.25">
          <joint name="knee_l" type="hinge" axis="0 1 0" range="0 2.8"/>
          <inertial pos="0 0 -0.125" mass="0.329" diaginertia="0.0028 0.0028 0.00028"/>
          <geom class="link" fromto="0 0 0 0 0 -0.25" size="0.012"/>
          <geom name="foot_l" class="foot" pos="0 0 -0.25" size="0.01"/>
          <site name="foot_l" type="sphere" pos="0 0 -0.25" size="0.015" rgba="0 1 0 0.3"/>
        </body>
      </body>
    </body>
  </worldbody>

  <actuator>
    <motor name="hip_r" joint="hip_r" gear="1" ctrlrange="-100 100" forcerange="-100 100"/>
    <motor name="knee_r" joint="knee_r" gear="1" ctrlrange="-100 100" forcerange="-100 100"/>
    <motor name="hip_l" joint="hip_l" gear="1" ctrlrange="-100 100" forcerange="-100 100"/>
    <motor name="knee_l" joint="knee_l" gear="1" ctrlrange="-100 100" forcerange="-100 100"/>
  </actuator>

  <sensor>
    <jointpos name="hip_r_pos" joint="hip_r"/>
    <jointvel name="hip_r_vel" joint="hip_r"/>
    <jointpos name="knee_r_pos" joint="knee_r"/>
    <jointvel name="knee_r_vel" joint="knee_r"/>
    <jointpos name="hip_l_pos" joint="hip_l"/>
    <jointvel name="hip_l_vel" joint="hip_l"/>
    <jointpos name="knee_l_pos" joint="knee_l"/>
    <jointvel name="knee_l_vel" joint="knee_l"/>
    <framequat name="imu_quat" objtype="site" objname="imu"/>
    <gyro name="imu_gyro" site="imu"/>
    <accelerometer name="imu_acc" site="imu"/>
    <touch name="foot_r_touch" site="foot_r"/>
    <touch name="foot_l_touch" site="foot_l"/>
  </sensor>

  <keyframe>
    <!-- standing: feet resting on z = 0, whole-body CoM straight above them (knees bent) -->
    <key name="stand" qpos="0 0.494456 0 -0.291327 0.491861 -0.291327 0.491861"/>
    <!-- walk start: feet staggered (right foot 6 cm ahead of the left), hip at 94 % of the leg length, whole-body
         CoM centred above the feet at x = 0 (the controller's start-up pose, see sim/) -->
    <key name="walk_start" qpos="-0.0264339 0.47 0 -0.512045 0.764686 -0.25264 0.764686"/>
  </keyframe>
</mujoco>
