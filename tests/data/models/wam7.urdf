<?xml version="1.0"?>
<!-- A 7R arm written from the Barrett WAM standard DH table (FIELD.md):
     a = [0, 0, 0.045, -0.045, 0, 0, 0], alpha = [-pi/2, pi/2, -pi/2, pi/2, -pi/2, pi/2, 0],
     d = [0, 0, 0.55, 0, 0.3, 0, 0.06]. Joint i+1's origin on link i is Tz(d_i) Tx(a_i) Rx(alpha_i).
     Written the way robot packages ship: materials, gazebo and transmission tags, package:// meshes
     (absent here). -->
<robot name="wam7" xmlns:xacro="http://www.ros.org/wiki/xacro">
  <material name="grey"><color rgba="0.6 0.6 0.6 1"/></material>
  <link name="base">
    <visual><geometry><mesh filename="package://wam_description/meshes/base.dae"/></geometry><material name="grey"/></visual>
    <collision><geometry><mesh filename="package://wam_description/meshes/base_convex.stl"/></geometry></collision>
    <inertial><mass value="9.97"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial>
  </link>
  <link name="link1"><visual><geometry><mesh filename="package://wam_description/meshes/l1.dae"/></geometry></visual></link>
  <link name="link2"/><link name="link3"/><link name="link4"/><link name="link5"/><link name="link6"/>
  <link name="link7"/><link name="tool"/>
  <joint name="j1" type="revolute"><parent link="base"/><child link="link1"/>
    <origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/><limit lower="-2.6" upper="2.6" effort="60" velocity="2"/>
    <dynamics damping="0.9" friction="0.1"/></joint>
  <joint name="j2" type="revolute"><parent link="link1"/><child link="link2"/>
    <origin xyz="0 0 0" rpy="-1.5707963267948966 0 0"/><axis xyz="0 0 1"/><limit lower="-2" upper="2" effort="60" velocity="2"/></joint>
  <joint name="j3" type="revolute"><parent link="link2"/><child link="link3"/>
    <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/><axis xyz="0 0 1"/><limit lower="-2.8" upper="2.8" effort="45" velocity="2"/></joint>
  <joint name="j4" type="revolute"><parent link="link3"/><child link="link4"/>
    <origin xyz="0.045 0 0.55" rpy="-1.5707963267948966 0 0"/><axis xyz="0 0 1"/><limit lower="-0.9" upper="3.1" effort="30" velocity="2"/></joint>
  <joint name="j5" type="revolute"><parent link="link4"/><child link="link5"/>
    <origin xyz="-0.045 0 0" rpy="1.5707963267948966 0 0"/><axis xyz="0 0 1"/><limit lower="-4.7" upper="1.3" effort="10" velocity="2"/></joint>
  <joint name="j6" type="revolute"><parent link="link5"/><child link="link6"/>
    <origin xyz="0 0 0.3" rpy="-1.5707963267948966 0 0"/><axis xyz="0 0 1"/><limit lower="-1.6" upper="1.6" effort="10" velocity="2"/></joint>
  <joint name="j7" type="continuous"><parent link="link6"/><child link="link7"/>
    <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/><axis xyz="0 0 1"/></joint>
  <joint name="tool_mount" type="fixed"><parent link="link7"/><child link="tool"/>
    <origin xyz="0 0 0.06" rpy="0 0 0"/></joint>
  <transmission name="j1_trans"><type>transmission_interface/SimpleTransmission</type>
    <joint name="j1"><hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface></joint>
    <actuator name="j1_motor"><mechanicalReduction>42</mechanicalReduction></actuator></transmission>
  <gazebo reference="link1"><material>Gazebo/Grey</material></gazebo>
  <gazebo><plugin name="gazebo_ros_control" filename="libgazebo_ros_control.so"/></gazebo>
</robot>
