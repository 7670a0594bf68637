<?xml version="1.0"?>
<!-- Demirel, Carbone, Ceccarelli, Kiper: hybrid (UU-(4-SS))-P leg (seed 001). Dimensions from
     Table 2 (mm in the paper), masses from Table 3 (g in the paper), here in SI. -->
<robot xmlns:xacro="http://www.ros.org/wiki/xacro">
  <xacro:property name="dml_l" value="0.150"/>    <!-- [m] platform length, Table 2 -->
  <xacro:property name="dml_w" value="0.130"/>    <!-- [m] platform width, Table 2 -->
  <xacro:property name="dml_h" value="0.010"/>    <!-- [m] platform thickness, Table 2 -->
  <xacro:property name="dml_l1" value="0.140"/>   <!-- [m] thigh, hip U-joint centre to knee U-joint centre, Table 2 -->
  <xacro:property name="dml_l2" value="0.211"/>   <!-- [m] initial length of the linear actuator L2 = l2 + s (knee U centre to foot point H), Table 2 -->
  <xacro:property name="dml_du" value="0.011"/>   <!-- [m] U-joint centre to cable anchor, d_UH = d_UK, Table 2 -->
  <xacro:property name="dml_cl" value="0.140"/>   <!-- [m] cable length, Table 2 (= l1: parallelograms) -->
  <xacro:property name="dml_H" value="0.351"/>    <!-- [m] total height l1 + l2, Table 2 -->
  <xacro:property name="dml_mH" value="0.095"/>   <!-- [kg] hip platform, Table 3 -->
  <xacro:property name="dml_mK" value="0.195"/>   <!-- [kg] knee platform, Table 3 -->
  <xacro:property name="dml_mF" value="0.195"/>   <!-- [kg] foot platform, Table 3 -->
  <xacro:property name="dml_mU" value="0.012"/>   <!-- [kg] each universal joint, Table 3 -->
  <xacro:property name="dml_mL1" value="0.074"/>  <!-- [kg] thigh, Table 3 -->
  <xacro:property name="dml_mA" value="0.080"/>   <!-- [kg] each rotary actuator (on the hip platform), Table 3 -->
  <xacro:property name="dml_m_cable" value="0.001"/> <!-- [kg] each cable: "almost negligible" (seed); pinleg assumption -->
  <xacro:property name="dml_r_cable" value="0.001"/> <!-- [m] cable radius; pinleg assumption -->
  <xacro:property name="dml_r_thigh" value="0.006"/> <!-- [m] thigh radius (inertia); pinleg assumption -->
  <xacro:property name="dml_theta_max" value="${radians(60)}"/>  <!-- [rad] hip U-joint range; pinleg assumption -->
  <xacro:property name="dml_stroke" value="0.060"/>   <!-- [m] linear actuator stroke each way from L2 = l2; pinleg assumption -->
  <xacro:property name="dml_torque" value="1.5"/>     <!-- [N·m] rotary actuator torque limit; pinleg assumption -->
  <xacro:property name="dml_force" value="30"/>       <!-- [N] linear actuator force limit; pinleg assumption -->
</robot>
