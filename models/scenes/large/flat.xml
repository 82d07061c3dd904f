<!-- Flat ground: the large robot (models/biped_large.xml) plus a floor plane. A template for your own scene:
     include the robot, then add terrain (see models/README.md). -->
<mujoco model="flat_large">
  <include file="../../biped_large.xml"/>
  <include file="../../walker.xml"/>
  <worldbody>
    <light name="sun" pos="3 -3 4" dir="-0.4 0.6 -0.7" directional="true"/>
    <geom name="floor" type="plane" size="0 0 0.05" rgba="0.8 0.8 0.8 1"/>
  </worldbody>
</mujoco>
