<?xml version="1.0"?>
<!-- A puck on a table (planar joint, normal z) carrying a pendulum (revolute about z). -->
<robot name="planar_slider">
  <link name="table"/><link name="puck"/><link name="arm"/>
  <joint name="slide" type="planar"><parent link="table"/><child link="puck"/>
    <origin xyz="0 0 0.1"/><axis xyz="0 0 1"/></joint>
  <joint name="pivot" type="revolute"><parent link="puck"/><child link="arm"/>
    <origin xyz="0.2 0 0"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
</robot>
