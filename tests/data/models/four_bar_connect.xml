<!-- A planar four-bar in the x-z plane (hinges about y), its loop closed the
     MuJoCo way: two equality connects on the coupler-rocker hinge line
     (6 equations standing for a revolute's 5). Ground A=(0,0,0), D=(3,0,0);
     crank A-B, B=(0,0,1); coupler B-C, C=(3,0,2); rocker D-C. -->
<mujoco model="four_bar_connect">
  <default><geom type="capsule" size="0.05"/></default>
  <worldbody>
    <body name="crank" pos="0 0 0">
      <joint name="A" type="hinge" axis="0 1 0"/>
      <geom fromto="0 0 0 0 0 1"/>
      <body name="coupler" pos="0 0 1">
        <joint name="B" type="hinge" axis="0 1 0"/>
        <geom fromto="0 0 0 3 0 1"/>
      </body>
    </body>
    <body name="rocker" pos="3 0 0">
      <joint name="D" type="hinge" axis="0 1 0"/>
      <geom fromto="0 0 0 0 0 2"/>
    </body>
  </worldbody>
  <equality>
    <connect name="C_front" body1="coupler" body2="rocker" anchor="3 0.1 1"/>
    <connect name="C_back" body1="coupler" body2="rocker" anchor="3 -0.1 1"/>
  </equality>
  <keyframe>
    <key name="open" qpos="0.3 0 0"/>
  </keyframe>
</mujoco>
