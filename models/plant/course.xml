<!-- Plant scene: the robot and the course terrain without the slipwalk.walker plugin, for hosts
     that run the controller themselves (the FMU co-simulation, examples/cosim_fmpy_mujoco.py). -->
<mujoco model="plant_course">
  <include file="../biped.xml"/>
  <include file="../terrain/course.xml"/>
</mujoco>
