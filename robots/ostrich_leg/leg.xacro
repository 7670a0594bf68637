<?xml version="1.0"?>
<!-- One ostrich leg: planar five-bar O-A-B-C-D in the leg's x-z plane, cranks OA (at O) and
     DC (at D) actuated, loop cut at B, foot E on the extension of AB, driven wheel at E.
     Joint axes are -y, so joint angles are counter-clockwise in the x-z picture (x forward,
     z up), as the seed's angles alpha, beta, theta. Joint coordinates are measured from the
     reference posture: crank_O = alpha - alpha0, crank_D = beta - beta0 [rad]. -->
<robot xmlns:xacro="http://www.ros.org/wiki/xacro" xmlns:pinleg="urn:pinleg">
  <xacro:macro name="ostrich_leg" params="prefix parent ox oy oz">
    <!-- Reference geometry, relative to O. -->
    <xacro:property name="xa" value="${ost_L1*cos(ost_alpha0)}"/>
    <xacro:property name="za" value="${ost_L1*sin(ost_alpha0)}"/>
    <xacro:property name="xd" value="${ost_L5}"/>
    <xacro:property name="xc" value="${ost_L5 + ost_L2*cos(ost_beta0)}"/>
    <xacro:property name="zc" value="${ost_L2*sin(ost_beta0)}"/>
    <xacro:property name="dac" value="${sqrt((xc-xa)**2 + (zc-za)**2)}"/>
    <xacro:property name="aac" value="${(ost_L3**2 - ost_L4**2 + dac**2)/(2*dac)}"/>
    <xacro:property name="hac" value="${sqrt(ost_L3**2 - aac**2)}"/>
    <!-- B: the lower intersection of circle(A, L3) and circle(C, L4) -->
    <xacro:property name="xb" value="${xa + aac*(xc-xa)/dac + hac*(zc-za)/dac}"/>
    <xacro:property name="zb" value="${za + aac*(zc-za)/dac - hac*(xc-xa)/dac}"/>
    <xacro:property name="xe" value="${xa + (ost_L3+ost_L6)/ost_L3*(xb-xa)}"/>
    <xacro:property name="ze" value="${za + (ost_L3+ost_L6)/ost_L3*(zb-za)}"/>

    <xacro:rod_link name="${prefix}crank_OA" m="${ost_m_crank}" ax="0" ay="0" az="0" bx="${xa}" by="0" bz="${za}" r="${ost_r_rod}" color="orange"/>
    <xacro:joint name="${prefix}crank_O" type="revolute" parent="${parent}" child="${prefix}crank_OA"
                 x="${ox}" y="${oy}" z="${oz}" axis="0 -1 0" lower="${radians(-200) - ost_alpha0}" upper="${radians(-40) - ost_alpha0}"
                 effort="${ost_crank_effort}" velocity="${ost_crank_speed}"/>
    <xacro:actuated joint="${prefix}crank_O"/>

    <xacro:rod_link name="${prefix}crank_DC" m="${ost_m_crank}" ax="0" ay="0" az="0" bx="${xc-xd}" by="0" bz="${zc}" r="${ost_r_rod}" color="orange"/>
    <xacro:joint name="${prefix}crank_D" type="revolute" parent="${parent}" child="${prefix}crank_DC"
                 x="${ox+xd}" y="${oy}" z="${oz}" axis="0 -1 0" lower="${radians(-140) - ost_beta0}" upper="${radians(20) - ost_beta0}"
                 effort="${ost_crank_effort}" velocity="${ost_crank_speed}"/>
    <xacro:actuated joint="${prefix}crank_D"/>

    <xacro:rod_link name="${prefix}link_AE" m="${ost_m_AE}" ax="0" ay="0" az="0" bx="${xe-xa}" by="0" bz="${ze-za}" r="${ost_r_rod}"/>
    <xacro:joint name="${prefix}knee_A" type="revolute" parent="${prefix}crank_OA" child="${prefix}link_AE"
                 x="${xa}" y="0" z="${za}" axis="0 -1 0" lower="${-pi}" upper="${pi}" effort="0" velocity="50"/>

    <xacro:rod_link name="${prefix}link_CB" m="${ost_m_CB}" ax="0" ay="0" az="0" bx="${xb-xc}" by="0" bz="${zb-zc}" r="${ost_r_rod}"/>
    <xacro:joint name="${prefix}knee_C" type="revolute" parent="${prefix}crank_DC" child="${prefix}link_CB"
                 x="${xc-xd}" y="0" z="${zc}" axis="0 -1 0" lower="${-pi}" upper="${pi}" effort="0" velocity="50"/>

    <xacro:loop name="${prefix}joint_B" type="revolute" link1="${prefix}link_AE" x1="${xb-xa}" y1="0" z1="${zb-za}"
                link2="${prefix}link_CB" x2="${xb-xc}" y2="0" z2="${zb-zc}" axis="0 -1 0"/>

    <xacro:foot name="${prefix}foot_E" parent="${prefix}link_AE" x="${xe-xa}" y="0" z="${ze-za}"/>

    <link name="${prefix}wheel">
      <inertial>
        <origin xyz="0 0 0" rpy="0 0 0"/>
        <mass value="${ost_m_wheel}"/>
        <inertia ixx="${ost_m_wheel*ost_r_wheel**2/4}" iyy="${ost_m_wheel*ost_r_wheel**2/2}" izz="${ost_m_wheel*ost_r_wheel**2/4}" ixy="0" ixz="0" iyz="0"/>
      </inertial>
      <visual>
        <origin xyz="0 0 0" rpy="${pi/2} 0 0"/>
        <geometry><cylinder radius="${ost_r_wheel}" length="${ost_w_wheel}"/></geometry>
        <material name="dark"/>
      </visual>
    </link>
    <!-- The wheel angle is a plain coordinate (revolute with wide limits), not a unit complex number. -->
    <xacro:joint name="${prefix}wheel" type="revolute" parent="${prefix}link_AE" child="${prefix}wheel"
                 x="${xe-xa}" y="0" z="${ze-za}" axis="0 -1 0" lower="-10000" upper="10000"
                 effort="${ost_wheel_effort}" velocity="100"/>
    <xacro:actuated joint="${prefix}wheel"/>
  </xacro:macro>
</robot>
