<!-- The Fig. 6 uneven-ground course (§4.1): stairs, 21° ramps, undulating and rough ground, laid
     out for 0.3 m/s from x = 0 (see models/terrain/make_course.py for the geometry). -->
<mujoco model="course">
  <include file="../biped.xml"/>
  <include file="../walker.xml"/>
  <include file="../terrain/course.xml"/>
</mujoco>
