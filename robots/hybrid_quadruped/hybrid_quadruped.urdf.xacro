<?xml version="1.0"?>
<!-- Quadruped (seed 000): a body on a free-flyer base with four hybrid legs, hips at
     (+-hip_x, +-hip_y, 0) of the body frame. At q = 0 the body frame is at the world origin. -->
<robot name="hybrid_quadruped" xmlns:xacro="http://www.ros.org/wiki/xacro" xmlns:pinleg="urn:pinleg">
  <xacro:include filename="../common/macros.xacro"/>
  <xacro:include filename="../hybrid_quadruped_leg/params.xacro"/>
  <xacro:include filename="../hybrid_quadruped_leg/leg.xacro"/>
  <xacro:materials/>
  <pinleg:base type="free_flyer"/>
  <link name="body">
    <inertial>
      <origin xyz="0 0 0.10" rpy="0 0 0"/>
      <mass value="${hq_m_body}"/>
      <inertia ixx="${hq_m_body*(0.5**2 + 0.25**2)/12}" iyy="${hq_m_body*(1.2**2 + 0.25**2)/12}"
               izz="${hq_m_body*(1.2**2 + 0.5**2)/12}" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.10" rpy="0 0 0"/>
      <geometry><box size="1.2 0.5 0.25"/></geometry>
      <material name="blue"/>
    </visual>
  </link>
  <xacro:hybrid_leg prefix="FL_" parent="body" ox="${hq_hip_x}" oy="${hq_hip_y}" oz="0" side="1"/>
  <xacro:hybrid_leg prefix="FR_" parent="body" ox="${hq_hip_x}" oy="${-hq_hip_y}" oz="0" side="-1"/>
  <xacro:hybrid_leg prefix="HL_" parent="body" ox="${-hq_hip_x}" oy="${hq_hip_y}" oz="0" side="1"/>
  <xacro:hybrid_leg prefix="HR_" parent="body" ox="${-hq_hip_x}" oy="${-hq_hip_y}" oz="0" side="-1"/>
</robot>
