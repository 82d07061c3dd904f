<!-- The slipwalk controller as a MuJoCo actuator plugin (mujoco_plugin/, libslipwalk_mujoco.so):
     one instance named "walker" and its 4 joint actuators. A scene includes this file after the
     robot (biped.xml or biped_large.xml: the preset follows the robot's mass).

     The robot keeps its motors hip_r, knee_r, hip_l, knee_l (group 0, ctrl 0 = no torque), so
     every sensor and actuator name is unchanged; the plugin's actuators are in group 1. Disable
     group 1 (<option actuatorgroupdisable="1"/>, or opt.disableactuator = 2 at run time) and the
     instance neither steps nor writes: the motors drive the robot (slipwalk walk --inprocess).
     A plant without the plugin (the FMU of issue 7) is a scene that does not include this file.

     Config keys (empty = default): robot (auto | paper | large), speed (m/s, 0.3), height (CoM
     height at support switch, m; preset's 0.40 m), torque_limit (N·m; 100 or 2500), noise (off |
     seed), qp (active-set | clarabel), placement (measured | predicted: Eq. 5 on the pendulum's
     velocity at the landing time, docs/walking.md, "Predicted foot placement"), the Table 3 gains com_kp_x com_kp_z com_kd_x com_kd_z
     swing_kp_x swing_kp_z swing_kd_x swing_kd_z posture_kp posture_kd, and the names it reads:
     joints ("hip_r knee_r hip_l knee_l"), imu_quat, imu_gyro, imu_acc, touch_r (foot_r_touch),
     touch_l (foot_l_touch). The desired speed can change while the robot walks: write it to the
     instance's plugin_state value 39 (README, "The MuJoCo plugin"). -->
<mujoco>
  <extension>
    <plugin plugin="slipwalk.walker">
      <instance name="walker">
        <config key="speed" value="0.3"/>
      </instance>
    </plugin>
  </extension>
  <actuator>
    <plugin name="walker_hip_r" joint="hip_r" plugin="slipwalk.walker" instance="walker" group="1"/>
    <plugin name="walker_knee_r" joint="knee_r" plugin="slipwalk.walker" instance="walker" group="1"/>
    <plugin name="walker_hip_l" joint="hip_l" plugin="slipwalk.walker" instance="walker" group="1"/>
    <plugin name="walker_knee_l" joint="knee_l" plugin="slipwalk.walker" instance="walker" group="1"/>
  </actuator>
</mujoco>
