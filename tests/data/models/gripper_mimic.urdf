<?xml version="1.0"?>
<!-- A two-finger gripper: the right finger mimics the left one (multiplier -1),
     so the hand has one freedom. Pads are collision boxes whose inner faces are
     at x = -0.04 and x = +0.04 when the fingers are upright (q = 0). -->
<robot name="gripper_mimic">
  <link name="palm">
    <collision><origin xyz="0 0 -0.01"/><geometry><box size="0.12 0.04 0.02"/></geometry></collision>
  </link>
  <link name="left_finger">
    <collision><origin xyz="0 0 0.1"/><geometry><box size="0.01 0.02 0.1"/></geometry></collision>
  </link>
  <link name="right_finger">
    <collision><origin xyz="0 0 0.1"/><geometry><box size="0.01 0.02 0.1"/></geometry></collision>
  </link>
  <joint name="left" type="revolute">
    <parent link="palm"/><child link="left_finger"/>
    <origin xyz="-0.045 0 0" rpy="0 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-0.5" upper="0.5" effort="10" velocity="1"/>
  </joint>
  <joint name="right" type="revolute">
    <parent link="palm"/><child link="right_finger"/>
    <origin xyz="0.045 0 0" rpy="0 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-0.5" upper="0.5" effort="10" velocity="1"/>
    <mimic joint="left" multiplier="-1" offset="0"/>
  </joint>
</robot>
