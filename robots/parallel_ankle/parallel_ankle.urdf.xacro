<?xml version="1.0"?>
<!-- A parallel ankle on a fixed shank: ankle universal joint (pitch, then roll) at the world
     origin, two linear actuators (universal joint at the shank, prismatic, spherical rod
     end at the foot). At q = 0 the rods run straight from T_i to B_i. -->
<robot name="parallel_ankle" xmlns:xacro="http://www.ros.org/wiki/xacro" xmlns:pinleg="urn:pinleg">
  <xacro:include filename="../common/macros.xacro"/>
  <xacro:include filename="params.xacro"/>
  <xacro:materials/>
  <pinleg:base type="fixed"/>

  <link name="shank">
    <xacro:rod_visual ax="0" ay="0" az="0.02" bx="0" by="0" bz="${pa_top_z + 0.05}" r="0.02" color="blue"/>
  </link>

  <!-- the ankle: pitch about y, then roll about x, both through A -->
  <xacro:massless_link name="ankle_cross"/>
  <xacro:joint name="ankle_pitch" type="revolute" parent="shank" child="ankle_cross" x="0" y="0" z="0"
               axis="0 1 0" lower="-0.8" upper="0.8" effort="0" velocity="20"/>
  <link name="foot_link">
    <xacro:rod_inertial m="${pa_m_foot}" ax="-0.06" ay="0" az="${pa_sole_z}" bx="0.14" by="0" bz="${pa_sole_z}" r="0.03"/>
    <xacro:rod_visual ax="-0.06" ay="0" az="${pa_sole_z}" bx="0.14" by="0" bz="${pa_sole_z}" r="0.03" color="grey"/>
  </link>
  <xacro:joint name="ankle_roll" type="revolute" parent="ankle_cross" child="foot_link" x="0" y="0" z="0"
               axis="1 0 0" lower="-0.6" upper="0.6" effort="0" velocity="20"/>
  <xacro:foot name="sole" parent="foot_link" x="0" y="0" z="${pa_sole_z}"/>

  <!-- one linear actuator: universal joint at T (about x, then y), prismatic along T -> B -->
  <xacro:macro name="actuator" params="side sy">
    <xacro:property name="tx" value="${pa_top_x}"/>
    <xacro:property name="ty" value="${sy * pa_top_y}"/>
    <xacro:property name="tz" value="${pa_top_z}"/>
    <xacro:property name="dx" value="${pa_end_x - tx}"/>
    <xacro:property name="dy" value="${sy * pa_end_y - ty}"/>
    <xacro:property name="dz" value="${pa_end_z - tz}"/>
    <xacro:property name="rod_len" value="${sqrt(dx*dx + dy*dy + dz*dz)}"/>
    <xacro:massless_link name="${side}_cross"/>
    <xacro:joint name="${side}_u1" type="revolute" parent="shank" child="${side}_cross" x="${tx}" y="${ty}" z="${tz}"
                 axis="1 0 0" lower="-1" upper="1" effort="0" velocity="20"/>
    <xacro:rod_link name="${side}_barrel" m="${pa_m_barrel}" ax="0" ay="0" az="0"
                    bx="${0.5*dx}" by="${0.5*dy}" bz="${0.5*dz}" r="${1.6*pa_r_rod}" color="dark"/>
    <xacro:joint name="${side}_u2" type="revolute" parent="${side}_cross" child="${side}_barrel" x="0" y="0" z="0"
                 axis="0 1 0" lower="-1" upper="1" effort="0" velocity="20"/>
    <xacro:rod_link name="${side}_rod" m="${pa_m_rod}" ax="${0.4*dx}" ay="${0.4*dy}" az="${0.4*dz}"
                    bx="${dx}" by="${dy}" bz="${dz}" r="${pa_r_rod}" color="orange"/>
    <xacro:joint name="${side}_actuator" type="prismatic" parent="${side}_barrel" child="${side}_rod" x="0" y="0" z="0"
                 axis="${dx/rod_len} ${dy/rod_len} ${dz/rod_len}" lower="${-pa_stroke}" upper="${pa_stroke}"
                 effort="${pa_force}" velocity="${pa_speed}"/>
    <xacro:actuated joint="${side}_actuator"/>
    <xacro:loop name="${side}_rod_end" type="spherical" link1="${side}_rod" x1="${dx}" y1="${dy}" z1="${dz}"
                link2="foot_link" x2="${pa_end_x}" y2="${sy * pa_end_y}" z2="${pa_end_z}"/>
  </xacro:macro>
  <xacro:actuator side="left" sy="1"/>
  <xacro:actuator side="right" sy="-1"/>
</robot>
