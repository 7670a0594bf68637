<?xml version="1.0"?>
<!-- A non-Grashof four-bar O-A-B-Q written the way a user writes a leg: the crank OA is actuated,
     the loop is cut at B. Its crank cannot turn all the way round, so some crank angles cannot
     be assembled. -->
<robot name="fourbar" xmlns:xacro="http://www.ros.org/wiki/xacro" xmlns:pinleg="urn:pinleg">
  <xacro:include filename="../../robots/common/macros.xacro"/>
  <xacro:arg name="coupler" default="0.05"/>
  <xacro:property name="lOA" value="0.08"/>
  <xacro:property name="lAB" value="$(arg coupler)"/>
  <xacro:property name="lQB" value="0.06"/>
  <xacro:property name="xq" value="0.10"/>
  <xacro:property name="a0" value="${radians(60)}"/>
  <xacro:property name="xa" value="${lOA*cos(a0)}"/>
  <xacro:property name="za" value="${lOA*sin(a0)}"/>
  <xacro:property name="d" value="${sqrt((xq-xa)**2 + za**2)}"/>
  <xacro:property name="ad" value="${(lAB**2 - lQB**2 + d**2)/(2*d)}"/>
  <xacro:property name="hd" value="${sqrt(lAB**2 - ad**2)}"/>
  <xacro:property name="xb" value="${xa + ad*(xq-xa)/d - hd*(0-za)/d}"/>
  <xacro:property name="zb" value="${za + ad*(0-za)/d + hd*(xq-xa)/d}"/>
  <link name="ground"/>
  <xacro:rod_link name="crank" m="0.1" ax="0" ay="0" az="0" bx="${xa}" by="0" bz="${za}" r="0.005"/>
  <xacro:rod_link name="coupler" m="0.1" ax="0" ay="0" az="0" bx="${xb-xa}" by="0" bz="${zb-za}" r="0.005"/>
  <xacro:rod_link name="rocker" m="0.1" ax="0" ay="0" az="0" bx="${xb-xq}" by="0" bz="${zb}" r="0.005"/>
  <xacro:joint name="crank" type="revolute" parent="ground" child="crank" x="0" y="0" z="0"
               axis="0 -1 0" lower="-3.2" upper="3.2" effort="5" velocity="10"/>
  <xacro:actuated joint="crank"/>
  <xacro:joint name="joint_A" type="revolute" parent="crank" child="coupler" x="${xa}" y="0" z="${za}"
               axis="0 -1 0" lower="-6.3" upper="6.3" effort="0" velocity="50"/>
  <xacro:joint name="joint_Q" type="revolute" parent="ground" child="rocker" x="${xq}" y="0" z="0"
               axis="0 -1 0" lower="-6.3" upper="6.3" effort="0" velocity="50"/>
  <xacro:loop name="joint_B" type="revolute" link1="coupler" x1="${xb-xa}" y1="0" z1="${zb-za}"
              link2="rocker" x2="${xb-xq}" y2="0" z2="${zb}" axis="0 -1 0"/>
  <xacro:foot name="tip" parent="coupler" x="${xb-xa}" y="0" z="${zb-za}"/>
</robot>
