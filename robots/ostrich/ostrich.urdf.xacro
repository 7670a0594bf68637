<?xml version="1.0"?>
<!-- Bionic ostrich wheel-legged biped (seed 002): a main body on a free-flyer base carrying two
     five-bar legs at y = ±hip_width/2. At q = 0 the body frame is at the world origin. -->
<robot name="ostrich" xmlns:xacro="http://www.ros.org/wiki/xacro" xmlns:pinleg="urn:pinleg">
  <xacro:include filename="../common/macros.xacro"/>
  <xacro:include filename="../ostrich_leg/params.xacro"/>
  <xacro:include filename="../ostrich_leg/leg.xacro"/>
  <xacro:materials/>
  <link name="body">
    <inertial>
      <origin xyz="${ost_L5/2} 0 0.05" rpy="0 0 0"/>
      <mass value="${ost_m_body + 2*ost_m_hip}"/>
      <inertia ixx="0.02" iyy="0.012" izz="0.02" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual>
      <origin xyz="${ost_L5/2} 0 0.05" rpy="0 0 0"/>
      <geometry><box size="0.16 ${ost_hip_width} 0.10"/></geometry>
      <material name="blue"/>
    </visual>
  </link>
  <pinleg:base type="free_flyer"/>
  <xacro:ostrich_leg prefix="left_" parent="body" ox="0" oy="${ost_hip_width/2}" oz="0"/>
  <xacro:ostrich_leg prefix="right_" parent="body" ox="0" oy="${-ost_hip_width/2}" oz="0"/>
</robot>
