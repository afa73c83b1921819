<?xml version="1.0"?>
<package format="2">
  <name>tiny_arm_description</name>
  <version>0.1.0</version>
  <description>A three-joint arm in the ROS-Industrial layout, for acdm's URDF tests.</description>
  <maintainer email="acdm@example.org">acdm</maintainer>
  <license>MIT</license>
</package>
