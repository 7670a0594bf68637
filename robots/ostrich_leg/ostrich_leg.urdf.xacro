<?xml version="1.0"?>
<!-- Single ostrich leg (seed 002) on a fixed hip plate; O is the origin of the world frame. -->
<robot name="ostrich_leg" xmlns:xacro="http://www.ros.org/wiki/xacro" xmlns:pinleg="urn:pinleg">
  <xacro:include filename="../common/macros.xacro"/>
  <xacro:include filename="params.xacro"/>
  <xacro:include filename="leg.xacro"/>
  <xacro:materials/>
  <link name="hip">
    <xacro:rod_inertial m="${ost_m_hip}" ax="-0.03" ay="0" az="0" bx="${ost_L5 + 0.03}" by="0" bz="0" r="0.02"/>
    <xacro:rod_visual ax="-0.03" ay="0" az="0" bx="${ost_L5 + 0.03}" by="0" bz="0" r="0.02" color="blue"/>
  </link>
  <pinleg:base type="fixed"/>
  <xacro:ostrich_leg prefix="" parent="hip" ox="0" oy="0" oz="0"/>
</robot>
