<!-- A hinged arm holding a free box by a weld (the box at the arm tip at qpos0).
     Keyframe "drift": the arm 0.05 rad on and the box left behind, as a soft weld
     drifts in simulation: assembled, the free body moved within the bound.
     Keyframe "far": the arm 0.5 rad on: refused. -->
<mujoco model="free_weld">
  <worldbody>
    <body name="arm"><joint name="A" type="hinge" axis="0 0 1"/><geom type="capsule" fromto="0 0 0 1 0 0" size="0.02"/></body>
    <body name="box" pos="1 0 0"><freejoint name="box_free"/><geom type="box" size="0.1 0.1 0.1"/></body>
  </worldbody>
  <equality><weld name="hold" body1="arm" body2="box"/></equality>
  <keyframe><key name="drift" qpos="0.05  1.001 0.002 0  1 0 0 0"/><key name="far" qpos="0.5  1 0 0  1 0 0 0"/></keyframe>
</mujoco>
