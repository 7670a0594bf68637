<?xml version="1.0"?>
<!-- Planar one-legged hopper with series elastic actuators (seed 004) in the x-z plane:
     planar floating base (base_x, base_z, base_pitch), main body, hip revolute (hip, angle
     alpha), upper leg, prismatic leg joint (leg, l - l0), lower leg with a round foot.
     At q = 0 the leg is vertical and uncompressed and the foot touches the ground z = 0.
     The springs of the SEAs act between these joints and their motors (Table I's stiffness and
     damping ratios, in each transmission's pinleg:series_elastic); the motor position is an
     input of the dynamics. units:=normalised|si; dims:=1 is the seed's 1-D hopper (base_x,
     base_pitch and hip fixed: the body and upper leg lumped). -->
<robot name="sea_hopper" xmlns:xacro="http://www.ros.org/wiki/xacro" xmlns:pinleg="urn:pinleg">
  <xacro:include filename="../common/macros.xacro"/>
  <xacro:include filename="params.xacro"/>
  <xacro:materials/>
  <pinleg:gravity xyz="0 0 ${-sea_g}"/>
  <link name="ground"/>
  <pinleg:base type="fixed"/>
  <xacro:massless_link name="base_x_link"/>
  <xacro:massless_link name="base_z_link"/>
  <xacro:joint name="base_x" type="${'prismatic' if sea_planar else 'fixed'}" parent="ground" child="base_x_link" x="0" y="0" z="${sea_l0 + sea_rfoot}"
               axis="1 0 0" lower="-1000" upper="1000" effort="0" velocity="1000"/>
  <xacro:joint name="base_z" type="prismatic" parent="base_x_link" child="base_z_link" x="0" y="0" z="0"
               axis="0 0 1" lower="-1000" upper="1000" effort="0" velocity="1000"/>
  <link name="body">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="${sea_m1}"/>
      <inertia ixx="${sea_j1}" iyy="${sea_j1}" izz="${sea_j1}" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual>
      <geometry><box size="${0.6*sea_l0} ${0.2*sea_l0} ${0.2*sea_l0}"/></geometry>
      <material name="blue"/>
    </visual>
  </link>
  <xacro:joint name="base_pitch" type="${'revolute' if sea_planar else 'fixed'}" parent="base_z_link" child="body" x="0" y="0" z="0"
               axis="0 -1 0" lower="-100" upper="100" effort="0" velocity="1000"/>
  <link name="upper_leg">
    <inertial>
      <origin xyz="0 0 ${-sea_l2}" rpy="0 0 0"/>
      <mass value="${sea_m2}"/>
      <inertia ixx="${sea_j2}" iyy="${sea_j2}" izz="${sea_j2}" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <xacro:rod_visual ax="0" ay="0" az="0" bx="0" by="0" bz="${-2*sea_l2}" r="${0.04*sea_l0}" color="orange"/>
  </link>
  <xacro:joint name="hip" type="${'revolute' if sea_planar else 'fixed'}" parent="body" child="upper_leg" x="0" y="0" z="0"
               axis="0 -1 0" lower="${-sea_hip_range}" upper="${sea_hip_range}" effort="${sea_torque}" velocity="1000"/>
  <xacro:if value="${sea_planar}">
    <xacro:sea_actuated joint="hip" stiffness="${sea_ka}" damping_ratio="${sea_zeta_a}" mass="${sea_leg_inertia}"/>
  </xacro:if>
  <link name="lower_leg">
    <inertial>
      <origin xyz="0 0 ${-(sea_l0 - sea_l3)}" rpy="0 0 0"/>
      <mass value="${sea_m3}"/>
      <inertia ixx="${sea_j3}" iyy="${sea_j3}" izz="${sea_j3}" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <xacro:rod_visual ax="0" ay="0" az="${-0.4*sea_l0}" bx="0" by="0" bz="${-sea_l0}" r="${0.02*sea_l0}" color="grey"/>
    <visual>
      <origin xyz="0 0 ${-sea_l0}" rpy="0 0 0"/>
      <geometry><sphere radius="${sea_rfoot}"/></geometry>
      <material name="dark"/>
    </visual>
  </link>
  <!-- leg = l - l0 (negative in compression), along the leg towards the foot -->
  <xacro:joint name="leg" type="prismatic" parent="upper_leg" child="lower_leg" x="0" y="0" z="0"
               axis="0 0 -1" lower="${-sea_stroke}" upper="${0.1*sea_l0}" effort="${sea_force}" velocity="1000"/>
  <xacro:sea_actuated joint="leg" stiffness="${sea_kl}" damping_ratio="${sea_zeta_l}" mass="${sea_leg_mass}"/>
  <!-- the foot centre; the contact point is sea_rfoot below it when the foot rolls on flat ground -->
  <xacro:foot name="foot" parent="lower_leg" x="0" y="0" z="${-sea_l0}"/>
</robot>
