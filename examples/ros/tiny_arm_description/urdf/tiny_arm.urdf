<?xml version="1.0"?>
<!-- A three-joint arm in the ROS-Industrial layout (names as in kuka_experimental's
     KR16: base_link, the fixed frame base beside it, joint_a1..a3, link_1..3, and the
     frames flange and tool0 on the last link). Meshes: STL by package://, one by a
     relative path, one COLLADA (.dae, not read by acdm) and one in a package that is
     not there (both dropped with a note). The rounded 1.5708 rad of joint_a2 is as
     such files have it. -->
<robot name="tiny_arm">
  <link name="base_link">
    <inertial><origin xyz="0 0 0.05"/><mass value="4"/>
      <inertia ixx="0.02" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.03"/></inertial>
    <visual><origin xyz="0 0 0.05"/>
      <geometry><mesh filename="package://tiny_arm_description/meshes/base.stl"/></geometry></visual>
    <collision><origin xyz="0 0 0.05"/>
      <geometry><mesh filename="package://tiny_arm_description/meshes/base.stl"/></geometry></collision>
  </link>
  <link name="base"/>
  <joint name="base_link-base" type="fixed">
    <origin xyz="0 0 0.1" rpy="0 0 0"/><parent link="base_link"/><child link="base"/>
  </joint>
  <link name="link_1">
    <inertial><origin xyz="0 0 0.15"/><mass value="3"/>
      <inertia ixx="0.03" ixy="0" ixz="0" iyy="0.03" iyz="0" izz="0.01"/></inertial>
    <visual><origin xyz="0 0 0.15"/>
      <geometry><mesh filename="package://tiny_arm_description/meshes/link_1.stl"/></geometry></visual>
    <collision><origin xyz="0 0 0.15"/><geometry><cylinder radius="0.06" length="0.3"/></geometry></collision>
  </link>
  <joint name="joint_a1" type="revolute">
    <origin xyz="0 0 0.1" rpy="0 0 0"/><parent link="base_link"/><child link="link_1"/>
    <axis xyz="0 0 -1"/><limit lower="-3.2" upper="3.2" effort="300" velocity="2.7"/>
  </joint>
  <link name="link_2">
    <inertial><origin xyz="0.2 0 0"/><mass value="2"/>
      <inertia ixx="0.002" ixy="0" ixz="0" iyy="0.03" iyz="0" izz="0.03"/></inertial>
    <visual><origin xyz="0.2 0 0" rpy="0 1.5708 0"/>
      <geometry><mesh filename="package://tiny_arm_description/meshes/link_2.dae"/></geometry></visual>
    <collision><origin xyz="0.2 0 0" rpy="0 1.5708 0"/>
      <geometry><mesh filename="package://tiny_arm_description/meshes/link_2.stl"/></geometry></collision>
  </link>
  <joint name="joint_a2" type="revolute">
    <origin xyz="0.05 0 0.3" rpy="1.5708 0 0"/><parent link="link_1"/><child link="link_2"/>
    <axis xyz="0 0 1"/><limit lower="-2.4" upper="0.6" effort="200" velocity="2.7"/>
  </joint>
  <link name="link_3">
    <inertial><origin xyz="0.15 0 0"/><mass value="1"/>
      <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.008" iyz="0" izz="0.008"/></inertial>
    <visual><origin xyz="0.15 0 0" rpy="0 1.5708 0"/>
      <geometry><mesh filename="../meshes/link_3.stl" scale="1 1 1"/></geometry></visual>
    <collision><origin xyz="0.15 0 0" rpy="0 1.5708 0"/>
      <geometry><mesh filename="package://missing_description/meshes/link_3.stl"/></geometry></collision>
  </link>
  <joint name="joint_a3" type="revolute">
    <origin xyz="0.4 0 0" rpy="0 0 0"/><parent link="link_2"/><child link="link_3"/>
    <axis xyz="0 0 1"/><limit lower="-2.1" upper="2.9" effort="100" velocity="3.1"/>
  </joint>
  <link name="flange"/>
  <joint name="joint_a3-flange" type="fixed">
    <origin xyz="0.3 0 0" rpy="0 0 0"/><parent link="link_3"/><child link="flange"/>
  </joint>
  <link name="tool0"/>
  <joint name="joint_a3-tool0" type="fixed">
    <origin xyz="0.3 0 0" rpy="0 1.5708 0"/><parent link="link_3"/><child link="tool0"/>
  </joint>
</robot>
