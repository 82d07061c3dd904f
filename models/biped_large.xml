<!--
  slipwalk planar biped, large (§4.1: "we increased the robot height to 1.2 m ... the robot mass
  was set to 65 kg"): the same structure, names, coordinates, signs, sensors and collision set-up
  as models/biped.xml (read its header); only the numbers differ.

  Scaling (the paper gives only height and mass; this is our choice, mirrored in
  RobotParams::large() in controller/src/params/robot.rs):
    lengths   L_b 0.26 m, L_1 = L_2 = 0.47 m, so L_b + L_1 + L_2 = 1.2 m; the leg length 0.94 m
              puts the 9 cm terrain height of §4.1 at the paper's ratio 0.096 (0.09/0.94);
    masses    every link × 65/4.874 (m_b 27.8456, m_1 14.1896, m_2 4.3876 kg; total 65.0000 kg);
    inertias  I × (m_large/m_small) × (L_large/L_small)^2 per link (I_b 0.1717, I_1 0.1791,
              I_2 0.1320 kg·m²), the rigid-body scaling of I ~ m L²;
    CoMs      at mid-length, as in biped.xml (torso 0.13 m above the hip, thigh and shank
              0.235 m below their proximal joint);
    torque    ±2500 N·m: the 100 N·m of §4.1 × mass ratio × leg-length ratio (τ ~ m g L,
              13.34 × 1.88 = 25.1), so that the large robot has the same torque margin;
    feet      spheres of radius 2 cm (touch sites 3 cm), friction 0.7.
  Physics timestep 0.5 ms, island discovery off and the knee stops (0–2.8 rad), as for the
  small robot.
-->
<mujoco model="slipwalk_biped_large">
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
      <geom type="sphere" contype="2" conaffinity="1" condim="3" priority="1"
            friction="0.7 0.005 0.0001" rgba="0.15 0.15 0.15 1"/>
    </default>
  </default>

  <worldbody>
    <body name="torso" pos="0 0 0.930778">
      <joint name="x" type="slide" axis="1 0 0"/>
      <joint name="z" type="slide" axis="0 0 1" ref="0.930778"/>
      <joint name="pitch" type="hinge" axis="0 1 0"/>
      <!-- m_b, I_b scaled; CoM at L_b/2 above the hip (assumption) -->
      <inertial pos="0 0 0.13" mass="27.8456" diaginertia="0.1717 0.1717 0.01717"/>
      <geom name="torso" type="capsule" fromto="0 0 0 0 0 0.26" size="0.055"
            contype="2" conaffinity="1" rgba="0.6 0.6 0.65 1"/>
      <site name="imu" pos="0 0 0.13" size="0.02" rgba="1 0.5 0 1"/>
      <camera name="side" mode="trackcom" pos="0 -3.5 0" xyaxes="1 0 0 0 0 1"/>

      <body name="thigh_r" pos="0 -0.09 0">
        <joint name="hip_r" type="hinge" axis="0 1 0"/>
        <!-- m_1, I_1 scaled; CoM at L_1/2 below the hip -->
        <inertial pos="0 0 -0.235" mass="14.1896" diaginertia="0.1791 0.1791 0.01791"/>
        <geom class="link" fromto="0 0 0 0 0 -0.47" size="0.028"/>
        <body name="shank_r" pos="0 0 -0.47">
          <joint name="knee_r" type="hinge" axis="0 1 0" range="0 2.8"/>
          <!-- m_2, I_2 scaled; CoM at L_2/2 below the knee -->
          <inertial pos="0 0 -0.235" mass="4.3876" diaginertia="0.132 0.132 0.0132"/>
          <geom class="link" fromto="0 0 0 0 0 -0.47" size="0.022"/>
          <geom name="foot_r" class="foot" pos="0 0 -0.47" size="0.02"/>
          <site name="foot_r" type="sphere" pos="0 0 -0.47" size="0.03" rgba="0 1 0 0.3"/>
        </body>
      </body>

      <body name="thigh_l" pos="0 0.09 0">
        <joint name="hip_l" type="hinge" axis="0 1 0"/>
        <inertial pos="0 0 -0.235" mass="14.1896" diaginertia="0.1791 0.1791 0.01791"/>
        <geom class="link" fromto="0 0 0 0 0 -0.47" size="0.028"/>
        <body name="shank_l" pos="0 0 -0.47">
          <joint name="knee_l" type="hinge" axis="0 1 0" range="0 2.8"/>
          <inertial pos="0 0 -0.235" mass="4.3876" diaginertia="0.132 0.132 0.0132"/>
          <geom class="link" fromto="0 0 0 0 0 -0.47" size="0.022"/>
          <geom name="foot_l" class="foot" pos="0 0 -0.47" size="0.02"/>
          <site name="foot_l" type="sphere" pos="0 0 -0.47" size="0.03" rgba="0 1 0 0.3"/>
        </body>
      </body>
    </body>
  </worldbody>

  <actuator>
    <motor name="hip_r" joint="hip_r" gear="1" ctrlrange="-2500 2500" forcerange="-2500 2500"/>
    <motor name="knee_r" joint="knee_r" gear="1" ctrlrange="-2500 2500" forcerange="-2500 2500"/>
    <motor name="hip_l" joint="hip_l" gear="1" ctrlrange="-2500 2500" forcerange="-2500 2500"/>
    <motor name="knee_l" joint="knee_l" gear="1" ctrlrange="-2500 2500" forcerange="-2500 2500"/>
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
    <key name="stand" qpos="0 0.930778 0 -0.291324 0.491854 -0.291324 0.491854"/>
    <!-- walk start: feet staggered (right foot 11.28 cm ahead of the left), hip at 94 % of the leg length, whole-body
         CoM centred above the feet at x = 0 (the controller's start-up pose, see sim/) -->
    <key name="walk_start" qpos="-0.0501121 0.8836 0 -0.515602 0.771443 -0.255841 0.771443"/>
  </keyframe>
</mujoco>
