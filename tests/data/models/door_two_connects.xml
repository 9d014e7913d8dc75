<!-- A door hung from the world by two equality connects on its hinge line (z):
     MuJoCo's way of writing a revolute, 6 equations for 5. -->
<mujoco model="door_two_connects">
  <worldbody>
    <body name="door" pos="0.5 0 1"><freejoint name="door_free"/><geom type="box" size="0.5 0.02 1"/></body>
  </worldbody>
  <equality>
    <connect name="top" body1="door" anchor="-0.5 0 1"/>
    <connect name="bottom" body1="door" anchor="-0.5 0 -1"/>
  </equality>
</mujoco>
