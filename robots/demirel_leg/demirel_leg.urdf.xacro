<?xml version="1.0"?>
<!-- Demirel hybrid leg (seed 001): (UU-(4-SS))-P. World frame at the hip U-joint centre O,
     z up (the paper's z points down: z_paper = -z). The thigh hangs from O by a U-joint whose
     axes are actuated (theta1 about -y, so x = l1 sin(theta1); theta2 about x), reaches the knee
     U-joint at l1 below, and the knee platform carries the foot on a prismatic actuator
     (s = L2 - l2, along -z). Four cables with spherical ends (here: a U-joint at the hip, whose
     spin about the cable is immaterial, and a spherical closure at the knee) at +-d_u along x
     and y form the parallelograms that keep the knee, hence the foot, in pure translation. The
     four cables give two redundant constraints (rank 10 of 12 rows), as the seed's CAD notes. -->
<robot name="demirel_leg" xmlns:xacro="http://www.ros.org/wiki/xacro" xmlns:pinleg="urn:pinleg">
  <xacro:include filename="../common/macros.xacro"/>
  <xacro:include filename="params.xacro"/>
  <xacro:materials/>
  <pinleg:base type="fixed"/>

  <link name="hip">
    <inertial>
      <origin xyz="0 0 ${dml_h/2}" rpy="0 0 0"/>
      <mass value="${dml_mH + 2*dml_mA}"/>
      <inertia ixx="${(dml_mH + 2*dml_mA)*(dml_w**2 + dml_h**2)/12}" iyy="${(dml_mH + 2*dml_mA)*(dml_l**2 + dml_h**2)/12}"
               izz="${(dml_mH + 2*dml_mA)*(dml_l**2 + dml_w**2)/12}" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual>
      <origin xyz="0 0 ${dml_h/2}" rpy="0 0 0"/>
      <geometry><box size="${dml_l} ${dml_w} ${dml_h}"/></geometry>
      <material name="blue"/>
    </visual>
  </link>

  <!-- hip U-joint: theta1 (actuator A) then theta2 (actuator B) -->
  <xacro:point_link name="hip_cross" m="${dml_mU}" x="0" y="0" z="0" r="0.008" color="dark"/>
  <xacro:joint name="theta1" type="revolute" parent="hip" child="hip_cross" x="0" y="0" z="0"
               axis="0 -1 0" lower="${-dml_theta_max}" upper="${dml_theta_max}" effort="${dml_torque}" velocity="10"/>
  <xacro:actuated joint="theta1"/>
  <xacro:rod_link name="thigh" m="${dml_mL1}" ax="0" ay="0" az="0" bx="0" by="0" bz="${-dml_l1}" r="${dml_r_thigh}" color="orange"/>
  <xacro:joint name="theta2" type="revolute" parent="hip_cross" child="thigh" x="0" y="0" z="0"
               axis="1 0 0" lower="${-dml_theta_max}" upper="${dml_theta_max}" effort="${dml_torque}" velocity="10"/>
  <xacro:actuated joint="theta2"/>

  <!-- knee U-joint: undoes theta2 then theta1 when the parallelograms hold -->
  <xacro:point_link name="knee_cross" m="${dml_mU}" x="0" y="0" z="0" r="0.008" color="dark"/>
  <xacro:joint name="knee_u1" type="revolute" parent="thigh" child="knee_cross" x="0" y="0" z="${-dml_l1}"
               axis="1 0 0" lower="${-pi}" upper="${pi}" effort="0" velocity="50"/>
  <link name="knee">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="${dml_mK}"/>
      <inertia ixx="${dml_mK*(dml_w**2 + dml_h**2)/12}" iyy="${dml_mK*(dml_l**2 + dml_h**2)/12}"
               izz="${dml_mK*(dml_l**2 + dml_w**2)/12}" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual>
      <geometry><box size="${dml_l} ${dml_w} ${dml_h}"/></geometry>
      <material name="grey"/>
    </visual>
  </link>
  <xacro:joint name="knee_u2" type="revolute" parent="knee_cross" child="knee" x="0" y="0" z="0"
               axis="0 -1 0" lower="${-pi}" upper="${pi}" effort="0" velocity="50"/>

  <!-- linear actuator: s = L2 - l2, positive lengthens the shank (foot goes down) -->
  <link name="foot">
    <inertial>
      <origin xyz="0 0 ${-dml_l2}" rpy="0 0 0"/>
      <mass value="${dml_mF}"/>
      <inertia ixx="${dml_mF*(dml_w**2 + dml_h**2)/12}" iyy="${dml_mF*(dml_l**2 + dml_h**2)/12}"
               izz="${dml_mF*(dml_l**2 + dml_w**2)/12}" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual>
      <origin xyz="0 0 ${-dml_l2}" rpy="0 0 0"/>
      <geometry><box size="${dml_l} ${dml_w} ${dml_h}"/></geometry>
      <material name="grey"/>
    </visual>
    <xacro:rod_visual ax="0" ay="0" az="0" bx="0" by="0" bz="${-dml_l2}" r="0.005" color="dark"/>
  </link>
  <xacro:joint name="s" type="prismatic" parent="knee" child="foot" x="0" y="0" z="0"
               axis="0 0 -1" lower="${-dml_stroke}" upper="${dml_stroke}" effort="${dml_force}" velocity="0.5"/>
  <xacro:actuated joint="s"/>
  <xacro:foot name="foot_H" parent="foot" x="0" y="0" z="${-dml_l2}"/>

  <!-- the four cables -->
  <xacro:macro name="cable" params="name dx dy">
    <xacro:massless_link name="${name}_cross"/>
    <xacro:joint name="${name}_u1" type="revolute" parent="hip" child="${name}_cross" x="${dx}" y="${dy}" z="0"
                 axis="1 0 0" lower="${-pi}" upper="${pi}" effort="0" velocity="50"/>
    <xacro:rod_link name="${name}" m="${dml_m_cable}" ax="0" ay="0" az="0" bx="0" by="0" bz="${-dml_cl}" r="${dml_r_cable}" color="dark"/>
    <xacro:joint name="${name}_u2" type="revolute" parent="${name}_cross" child="${name}" x="0" y="0" z="0"
                 axis="0 -1 0" lower="${-pi}" upper="${pi}" effort="0" velocity="50"/>
    <xacro:loop name="${name}_knee_S" type="spherical" link1="${name}" x1="0" y1="0" z1="${-dml_cl}"
                link2="knee" x2="${dx}" y2="${dy}" z2="0"/>
  </xacro:macro>
  <xacro:cable name="cable_xp" dx="${dml_du}" dy="0"/>
  <xacro:cable name="cable_xn" dx="${-dml_du}" dy="0"/>
  <xacro:cable name="cable_yp" dx="0" dy="${dml_du}"/>
  <xacro:cable name="cable_yn" dx="0" dy="${-dml_du}"/>
</robot>
