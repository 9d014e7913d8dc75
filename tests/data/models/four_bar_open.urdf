<?xml version="1.0"?>
<!-- The open tree of a planar four-bar in the x-z plane (hinges about y):
     ground A=(0,0,0), D=(3,0,0); crank A-B with B=(0,0,1); coupler B-C with
     C=(3,0,2); rocker D-C. URDF has no loops: four_bar_urdf.yaml closes it. -->
<robot name="four_bar_open">
  <link name="base"/><link name="crank"/><link name="coupler"/><link name="rocker"/>
  <joint name="A" type="continuous"><parent link="base"/><child link="crank"/>
    <origin xyz="0 0 0"/><axis xyz="0 1 0"/></joint>
  <joint name="B" type="continuous"><parent link="crank"/><child link="coupler"/>
    <origin xyz="0 0 1"/><axis xyz="0 1 0"/></joint>
  <joint name="D" type="continuous"><parent link="base"/><child link="rocker"/>
    <origin xyz="3 0 0"/><axis xyz="0 1 0"/></joint>
</robot>
