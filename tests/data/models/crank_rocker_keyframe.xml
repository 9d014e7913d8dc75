<!-- The Grashof crank-rocker (ground 1.0, crank 0.5, coupler 1.2, rocker 0.8) in
     the x-y plane, hinges about z, its loop closed the MuJoCo way by two
     equality connects on the coupler-rocker hinge line (z = +-0.1).
     qpos0: crank along +x, A = (0,0), B = (0.5,0), D = (1,0),
     C = (1.55, sqrt(0.3375)) (the branch with C above the ground line).
     Keyframe "closed": the crank at 0.6 rad and the coupler and rocker hinges at
     the closed-form four-bar position there (intersection of the circles about
     B and D). Keyframe "recorded": the same, the crank 0.01 rad off (0.61), as a
     soft-constraint simulation records it: the loop is open by 0.017 and
     assembles. Keyframe "wrong": the crank 0.4 rad off: refused. -->
<mujoco model="crank_rocker_keyframe">
  <default><geom type="capsule" size="0.02"/></default>
  <worldbody>
    <body name="crank" pos="0 0 0">
      <joint name="A" type="hinge" axis="0 0 1"/>
      <geom fromto="0 0 0 0.5 0 0"/>
      <body name="coupler" pos="0.5 0 0">
        <joint name="B" type="hinge" axis="0 0 1"/>
        <geom fromto="0 0 0 1.05 0.580947501931113 0"/>
      </body>
    </body>
    <body name="rocker" pos="1 0 0">
      <joint name="D" type="hinge" axis="0 0 1"/>
      <geom fromto="0 0 0 0.55 0.580947501931113 0"/>
    </body>
  </worldbody>
  <equality>
    <connect name="C_front" body1="coupler" body2="rocker" anchor="1.05 0.580947501931113 0.1"/>
    <connect name="C_back" body1="coupler" body2="rocker" anchor="1.05 0.580947501931113 -0.1"/>
  </equality>
  <keyframe>
    <key name="closed" qpos="0.6 -0.882175609750840 -0.058280169983569"/>
    <key name="recorded" qpos="0.61 -0.882175609750840 -0.058280169983569"/>
    <key name="wrong" qpos="1.0 -0.882175609750840 -0.058280169983569"/>
  </keyframe>
</mujoco>
