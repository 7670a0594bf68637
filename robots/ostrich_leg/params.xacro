<?xml version="1.0"?>
<!-- Parameters of the bionic ostrich leg (seed 002), in SI units.
     The seed names the five-bar O-A-B-C-D with foot E on the extension of AB and gives no
     numbers: every value below is a pinleg design assumption for a ~4 kg wheel-legged biped
     driven by SPT5410 servos (the seed's servo: 10 kg·cm ≈ 1 N·m). -->
<robot xmlns:xacro="http://www.ros.org/wiki/xacro">
  <xacro:property name="ost_L1" value="0.10"/>   <!-- [m] OA, crank driven at O -->
  <xacro:property name="ost_L2" value="0.10"/>   <!-- [m] DC, crank driven at D -->
  <xacro:property name="ost_L3" value="0.20"/>   <!-- [m] AB -->
  <xacro:property name="ost_L4" value="0.20"/>   <!-- [m] BC -->
  <xacro:property name="ost_L5" value="0.06"/>   <!-- [m] OD, between the crank pivots -->
  <xacro:property name="ost_L6" value="0.10"/>   <!-- [m] BE, extension of AB to the foot E -->
  <xacro:property name="ost_alpha0" value="${radians(-120)}"/> <!-- [rad] reference angle of OA from +x (counter-clockwise in the x-z plane) -->
  <xacro:property name="ost_beta0" value="${radians(-60)}"/>   <!-- [rad] reference angle of DC -->
  <xacro:property name="ost_m_crank" value="0.05"/>  <!-- [kg] each crank -->
  <xacro:property name="ost_m_AE" value="0.12"/>     <!-- [kg] link A-B-E -->
  <xacro:property name="ost_m_CB" value="0.08"/>     <!-- [kg] link C-B -->
  <xacro:property name="ost_m_wheel" value="0.20"/>  <!-- [kg] wheel at E -->
  <xacro:property name="ost_r_wheel" value="0.05"/>  <!-- [m] wheel radius -->
  <xacro:property name="ost_w_wheel" value="0.02"/>  <!-- [m] wheel width (its contact line across the tread) -->
  <xacro:property name="ost_r_rod" value="0.008"/>   <!-- [m] link radius (inertia, visuals) -->
  <xacro:property name="ost_m_hip" value="0.30"/>    <!-- [kg] hip plate with both servos -->
  <xacro:property name="ost_crank_effort" value="1.0"/>  <!-- [N·m] servo stall torque -->
  <xacro:property name="ost_crank_speed" value="6.0"/>   <!-- [rad/s] servo speed -->
  <xacro:property name="ost_wheel_effort" value="0.5"/>  <!-- [N·m] wheel motor -->
  <xacro:property name="ost_m_body" value="2.0"/>    <!-- [kg] biped main body (battery, computer) -->
  <xacro:property name="ost_hip_width" value="0.24"/> <!-- [m] distance between the two legs -->
</robot>
