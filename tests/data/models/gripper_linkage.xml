<!-- A two-finger gripper whose fingers are four-bar linkages (hinges about y),
     each closed by one equality connect (3 equations, one out of the plane and
     dependent), the two drivers tied by an equality joint (right = -left). -->
<mujoco model="gripper_linkage">
  <worldbody>
    <body name="l_crank"><joint name="l_drive" type="hinge" axis="0 1 0"/>
      <geom type="capsule" fromto="0 0 0 0 0 1" size="0.05"/>
      <body name="l_coupler" pos="0 0 1"><joint name="l_B" type="hinge" axis="0 1 0"/>
        <geom type="capsule" fromto="0 0 0 -3 0 1" size="0.05"/></body>
    </body>
    <body name="l_rocker" pos="-3 0 0"><joint name="l_D" type="hinge" axis="0 1 0"/>
      <geom type="capsule" fromto="0 0 0 0 0 2" size="0.05"/></body>
    <body name="r_crank" pos="1 0 0"><joint name="r_drive" type="hinge" axis="0 1 0"/>
      <geom type="capsule" fromto="0 0 0 0 0 1" size="0.05"/>
      <body name="r_coupler" pos="0 0 1"><joint name="r_B" type="hinge" axis="0 1 0"/>
        <geom type="capsule" fromto="0 0 0 3 0 1" size="0.05"/></body>
    </body>
    <body name="r_rocker" pos="4 0 0"><joint name="r_D" type="hinge" axis="0 1 0"/>
      <geom type="mesh" mesh="pad"/></body>
  </worldbody>
  <asset><mesh name="pad" file="meshes/absent_pad.stl"/></asset>
  <equality>
    <connect name="l_close" body1="l_coupler" body2="l_rocker" anchor="-3 0 1"/>
    <connect name="r_close" body1="r_coupler" body2="r_rocker" anchor="3 0 1"/>
    <joint name="tie" joint1="r_drive" joint2="l_drive" polycoef="0 -1 0 0 0"/>
  </equality>
</mujoco>
