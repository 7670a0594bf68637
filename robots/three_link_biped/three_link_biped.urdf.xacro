<?xml version="1.0"?>
<!-- Three-link planar biped (seed 003) in the x-z plane. Joint axes are -y, so angles are
     counter-clockwise in the x-z picture (x forward, z up). At q = 0 the legs and torso are
     vertical, the hip at height r, both feet at the origin.
     Coordinates: stance = absolute angle of the stance leg from the vertical (passive);
     swing_hip and torso_hip = angles of the swing leg and torso relative to the stance leg
     (actuated). The seed's absolute angles are (stance, stance + swing_hip, stance + torso_hip).
     base:=pinned   the stance foot is a pin joint to the ground;
     base:=floating planar floating base (x, z) at the hip, as the seed's extended model q_e. -->
<robot name="three_link_biped" xmlns:xacro="http://www.ros.org/wiki/xacro" xmlns:pinleg="urn:pinleg">
  <xacro:include filename="../common/macros.xacro"/>
  <xacro:include filename="params.xacro"/>
  <!-- a massless rod drawn along a point-mass link, from (0, 0, za) to (0, 0, zb) -->
  <xacro:macro name="drawn_rod" params="link za zb color">
    <link name="${link}_rod">
      <xacro:rod_visual ax="0" ay="0" az="${za}" bx="0" by="0" bz="${zb}" r="0.02" color="${color}"/>
    </link>
    <xacro:fixed_joint name="${link}_rod_fixed" parent="${link}" child="${link}_rod" x="0" y="0" z="0"/>
  </xacro:macro>
  <xacro:arg name="base" default="pinned"/>
  <xacro:materials/>
  <pinleg:gravity xyz="0 0 ${-tlb_g}"/>
  <link name="ground"/>
  <pinleg:base type="fixed"/>
  <!-- reference posture: a symmetric step, stance leg 0.15 rad behind the vertical through the
       hip, swing foot ahead, torso upright -->
  <pinleg:reference joint="stance" value="-0.15"/>
  <pinleg:reference joint="swing_hip" value="0.30"/>
  <pinleg:reference joint="torso_hip" value="0.15"/>

  <xacro:if value="${'$(arg base)' == 'pinned'}">
    <!-- stance leg frame at the stance foot -->
    <xacro:point_link name="stance_leg" m="${tlb_m}" x="0" y="0" z="${tlb_r/2}" color="blue"/>
    <xacro:joint name="stance" type="revolute" parent="ground" child="stance_leg" x="0" y="0" z="0"
                 axis="0 -1 0" lower="${-pi}" upper="${pi}" effort="0" velocity="100"/>
    <xacro:property name="hip_z" value="${tlb_r}"/>
    <xacro:foot name="stance_foot" parent="stance_leg" x="0" y="0" z="0"/>
    <xacro:drawn_rod link="stance_leg" za="0" zb="${tlb_r}" color="blue"/>
  </xacro:if>
  <xacro:if value="${'$(arg base)' == 'floating'}">
    <xacro:massless_link name="base_x_link"/>
    <xacro:massless_link name="base_z_link"/>
    <xacro:joint name="base_x" type="prismatic" parent="ground" child="base_x_link" x="0" y="0" z="${tlb_r}"
                 axis="1 0 0" lower="-1000" upper="1000" effort="0" velocity="100"/>
    <xacro:joint name="base_z" type="prismatic" parent="base_x_link" child="base_z_link" x="0" y="0" z="0"
                 axis="0 0 1" lower="-1000" upper="1000" effort="0" velocity="100"/>
    <!-- stance leg frame at the hip -->
    <xacro:point_link name="stance_leg" m="${tlb_m}" x="0" y="0" z="${-tlb_r/2}" color="blue"/>
    <xacro:joint name="stance" type="revolute" parent="base_z_link" child="stance_leg" x="0" y="0" z="0"
                 axis="0 -1 0" lower="${-pi}" upper="${pi}" effort="0" velocity="100"/>
    <xacro:property name="hip_z" value="0"/>
    <xacro:foot name="stance_foot" parent="stance_leg" x="0" y="0" z="${-tlb_r}"/>
    <xacro:drawn_rod link="stance_leg" za="0" zb="${-tlb_r}" color="blue"/>
  </xacro:if>

  <xacro:point_link name="hip" m="${tlb_Mh}" x="0" y="0" z="0" r="0.06" color="dark"/>
  <xacro:fixed_joint name="hip_fixed" parent="stance_leg" child="hip" x="0" y="0" z="${hip_z}"/>

  <xacro:point_link name="swing_leg" m="${tlb_m}" x="0" y="0" z="${-tlb_r/2}" color="orange"/>
  <xacro:joint name="swing_hip" type="revolute" parent="stance_leg" child="swing_leg" x="0" y="0" z="${hip_z}"
               axis="0 -1 0" lower="${-pi}" upper="${pi}" effort="${tlb_effort}" velocity="100"/>
  <xacro:actuated joint="swing_hip"/>
  <xacro:foot name="swing_foot" parent="swing_leg" x="0" y="0" z="${-tlb_r}"/>
  <xacro:drawn_rod link="swing_leg" za="0" zb="${-tlb_r}" color="orange"/>

  <xacro:point_link name="torso" m="${tlb_Mt}" x="0" y="0" z="${tlb_l}" color="red"/>
  <xacro:joint name="torso_hip" type="revolute" parent="stance_leg" child="torso" x="0" y="0" z="${hip_z}"
               axis="0 -1 0" lower="${-pi}" upper="${pi}" effort="${tlb_effort}" velocity="100"/>
  <xacro:actuated joint="torso_hip"/>
  <xacro:drawn_rod link="torso" za="0" zb="${tlb_l}" color="red"/>
</robot>
