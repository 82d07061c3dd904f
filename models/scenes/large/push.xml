<!-- Push recovery (§4.1, last paragraph: a 0.1 s push of 5 N·s total during single support while
     walking at 0.1 m/s): flat ground. The push is applied by the runner as
     xfrc_applied on body "torso" (world frame, at the torso's CoM); the scene adds nothing else. -->
<mujoco model="push_large">
  <include file="../../biped_large.xml"/>
  <include file="../../walker.xml"/>
  <worldbody>
    <light name="sun" pos="3 -3 4" dir="-0.4 0.6 -0.7" directional="true"/>
    <geom name="floor" type="plane" size="0 0 0.05" rgba="0.8 0.8 0.8 1"/>
  </worldbody>
</mujoco>
