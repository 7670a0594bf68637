<?xml version="1.0"?>
<!-- Parameters of a parallel ankle, in SI units: the foot pitches and rolls on a universal
     joint at the ankle centre A (the world origin), driven by two linear actuators behind
     the shank. Each actuator hangs from the shank on a universal joint at T_i and reaches
     the foot at a spherical rod end B_i, the layout of Cassie's, Digit's and most
     humanoids' ankles. Every value is a pinleg design assumption. -->
<robot xmlns:xacro="http://www.ros.org/wiki/xacro">
  <xacro:property name="pa_top_x" value="-0.04"/>    <!-- [m] T_i behind the ankle axis (x) -->
  <xacro:property name="pa_top_y" value="0.03"/>     <!-- [m] T_i half spacing (± y) -->
  <xacro:property name="pa_top_z" value="0.25"/>     <!-- [m] T_i above the ankle centre -->
  <xacro:property name="pa_end_x" value="-0.05"/>    <!-- [m] B_i behind the ankle centre, foot frame -->
  <xacro:property name="pa_end_y" value="0.035"/>    <!-- [m] B_i half spacing (± y) -->
  <xacro:property name="pa_end_z" value="-0.01"/>    <!-- [m] B_i below the ankle centre -->
  <xacro:property name="pa_sole_z" value="-0.06"/>   <!-- [m] sole (contact point) below A -->
  <xacro:property name="pa_stroke" value="0.03"/>    <!-- [m] actuator stroke, each way -->
  <xacro:property name="pa_force" value="2000"/>     <!-- [N] actuator force limit -->
  <xacro:property name="pa_speed" value="0.3"/>      <!-- [m/s] actuator speed limit -->
  <xacro:property name="pa_m_foot" value="0.8"/>     <!-- [kg] foot -->
  <xacro:property name="pa_m_barrel" value="0.15"/>  <!-- [kg] each actuator barrel -->
  <xacro:property name="pa_m_rod" value="0.05"/>     <!-- [kg] each actuator rod -->
  <xacro:property name="pa_r_rod" value="0.008"/>    <!-- [m] rod radius (inertia, visuals) -->
</robot>
