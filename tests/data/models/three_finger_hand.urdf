<?xml version="1.0"?>
<!-- A three-finger hand: fingers at 0, 120 and 240 degrees around the palm, each a proximal and a
     distal phalanx flexing about the tangential axis, the distal joint mimicking the proximal one
     (one actuator a finger). At q = 0 the fingertip spheres (radius 0.01) touch a sphere of radius
     0.03 centred at (0, 0, 0.12). -->
<robot name="three_finger_hand">
  <link name="palm"><collision><origin xyz="0 0 -0.01"/><geometry><cylinder radius="0.08" length="0.02"/></geometry></collision></link>
  <link name="prox_1"/>
  <link name="dist_1"><collision><origin xyz="-0.02 0 0.04"/><geometry><sphere radius="0.01"/></geometry></collision></link>
  <joint name="flex_1" type="revolute"><parent link="palm"/><child link="prox_1"/>
    <origin xyz="0.06 0.0 0" rpy="0 0 0.0"/><axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="5" velocity="2"/></joint>
  <joint name="tip_1" type="revolute"><parent link="prox_1"/><child link="dist_1"/>
    <origin xyz="0 0 0.08"/><axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="5" velocity="2"/>
    <mimic joint="flex_1" multiplier="1" offset="0"/></joint>
  <link name="prox_2"/>
  <link name="dist_2"><collision><origin xyz="-0.02 0 0.04"/><geometry><sphere radius="0.01"/></geometry></collision></link>
  <joint name="flex_2" type="revolute"><parent link="palm"/><child link="prox_2"/>
    <origin xyz="-0.029999999999999985 0.05196152422706632 0" rpy="0 0 2.0943951023931953"/><axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="5" velocity="2"/></joint>
  <joint name="tip_2" type="revolute"><parent link="prox_2"/><child link="dist_2"/>
    <origin xyz="0 0 0.08"/><axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="5" velocity="2"/>
    <mimic joint="flex_2" multiplier="1" offset="0"/></joint>
  <link name="prox_3"/>
  <link name="dist_3"><collision><origin xyz="-0.02 0 0.04"/><geometry><sphere radius="0.01"/></geometry></collision></link>
  <joint name="flex_3" type="revolute"><parent link="palm"/><child link="prox_3"/>
    <origin xyz="-0.030000000000000027 -0.0519615242270663 0" rpy="0 0 4.1887902047863905"/><axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="5" velocity="2"/></joint>
  <joint name="tip_3" type="revolute"><parent link="prox_3"/><child link="dist_3"/>
    <origin xyz="0 0 0.08"/><axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="5" velocity="2"/>
    <mimic joint="flex_3" multiplier="1" offset="0"/></joint>
</robot>
