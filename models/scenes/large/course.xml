<!-- The Fig. 6 course for the large robot: the same terrain as scenes/course.xml (§4.1: "This
     robot walked in the same environment"); geometry in models/terrain/make_course.py. -->
<mujoco model="course_large">
  <include file="../../biped_large.xml"/>
  <include file="../../walker.xml"/>
  <include file="../../terrain/course.xml"/>
</mujoco>
