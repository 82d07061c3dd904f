<!-- Flat ground: a floor plane and a light (for models/plant/flat.xml). -->
<mujoco>
  <worldbody>
    <light name="sun" pos="3 -3 4" dir="-0.4 0.6 -0.7" directional="true"/>
    <geom name="floor" type="plane" size="0 0 0.05" rgba="0.8 0.8 0.8 1"/>
  </worldbody>
</mujoco>
