<?xml version="1.0"?>
<!-- One hybrid leg (seed 000) on a fixed torso; the hip point O is the world origin. -->
<robot name="hybrid_quadruped_leg" xmlns:xacro="http://www.ros.org/wiki/xacro" xmlns:pinleg="urn:pinleg">
  <xacro:include filename="../common/macros.xacro"/>
  <xacro:include filename="params.xacro"/>
  <xacro:include filename="leg.xacro"/>
  <xacro:materials/>
  <pinleg:base type="fixed"/>
  <link name="torso"/>
  <xacro:hybrid_leg prefix="" parent="torso" ox="0" oy="0" oz="0" side="1"/>
</robot>
