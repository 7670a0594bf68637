<?xml version="1.0"?>
<!-- Shared building blocks of pinleg's robots.
     Convention used by every robot: each link frame sits at the joint that carries it, with
     world orientation at the reference posture, so q = 0 IS the reference posture and every
     loop is closed there by construction. Points are given in link coordinates [m]. -->
<robot xmlns:xacro="http://www.ros.org/wiki/xacro" xmlns:pinleg="urn:pinleg">

  <!-- Inertial of a solid rod (cylinder of radius r [m], mass m [kg]) from point a to point b,
       both in link coordinates: I = It (1 - u u^T) + Ia u u^T about the midpoint. -->
  <xacro:macro name="rod_inertial" params="m ax ay az bx by bz r">
    <xacro:property name="rl" value="${sqrt((bx-ax)**2 + (by-ay)**2 + (bz-az)**2)}"/>
    <xacro:property name="ux" value="${(bx-ax)/rl}"/>
    <xacro:property name="uy" value="${(by-ay)/rl}"/>
    <xacro:property name="uz" value="${(bz-az)/rl}"/>
    <xacro:property name="it" value="${m*(3*r*r + rl*rl)/12}"/>
    <xacro:property name="ia" value="${m*r*r/2}"/>
    <inertial>
      <origin xyz="${(ax+bx)/2} ${(ay+by)/2} ${(az+bz)/2}" rpy="0 0 0"/>
      <mass value="${m}"/>
      <inertia ixx="${it + (ia-it)*ux*ux}" iyy="${it + (ia-it)*uy*uy}" izz="${it + (ia-it)*uz*uz}"
               ixy="${(ia-it)*ux*uy}" ixz="${(ia-it)*ux*uz}" iyz="${(ia-it)*uy*uz}"/>
    </inertial>
  </xacro:macro>

  <!-- Visual cylinder from a to b (link coordinates). -->
  <xacro:macro name="rod_visual" params="ax ay az bx by bz r color">
    <xacro:property name="rl" value="${sqrt((bx-ax)**2 + (by-ay)**2 + (bz-az)**2)}"/>
    <visual>
      <origin xyz="${(ax+bx)/2} ${(ay+by)/2} ${(az+bz)/2}"
              rpy="0 ${acos(max(-1.0, min(1.0, (bz-az)/rl)))} ${atan2(by-ay, bx-ax)}"/>
      <geometry><cylinder radius="${r}" length="${rl}"/></geometry>
      <material name="${color}"/>
    </visual>
  </xacro:macro>

  <!-- A link that is a rod from a to b (link coordinates). -->
  <xacro:macro name="rod_link" params="name m ax ay az bx by bz r color:=grey">
    <link name="${name}">
      <xacro:rod_inertial m="${m}" ax="${ax}" ay="${ay}" az="${az}" bx="${bx}" by="${by}" bz="${bz}" r="${r}"/>
      <xacro:rod_visual ax="${ax}" ay="${ay}" az="${az}" bx="${bx}" by="${by}" bz="${bz}" r="${r}" color="${color}"/>
    </link>
  </xacro:macro>

  <!-- A point mass m [kg] at (x, y, z) of the link frame (zero rotational inertia). -->
  <xacro:macro name="point_link" params="name m x y z r:=0.03 color:=grey">
    <link name="${name}">
      <inertial>
        <origin xyz="${x} ${y} ${z}" rpy="0 0 0"/>
        <mass value="${m}"/>
        <inertia ixx="0" iyy="0" izz="0" ixy="0" ixz="0" iyz="0"/>
      </inertial>
      <visual>
        <origin xyz="${x} ${y} ${z}" rpy="0 0 0"/>
        <geometry><sphere radius="${r}"/></geometry>
        <material name="${color}"/>
      </visual>
    </link>
  </xacro:macro>

  <!-- A link with no mass (an intermediate frame of a compound joint). -->
  <xacro:macro name="massless_link" params="name">
    <link name="${name}"/>
  </xacro:macro>

  <!-- Revolute or prismatic joint; (x, y, z) is the joint origin in the parent link frame. -->
  <xacro:macro name="joint" params="name type parent child x y z axis lower upper effort velocity">
    <joint name="${name}" type="${type}">
      <parent link="${parent}"/>
      <child link="${child}"/>
      <origin xyz="${x} ${y} ${z}" rpy="0 0 0"/>
      <axis xyz="${axis}"/>
      <limit lower="${lower}" upper="${upper}" effort="${effort}" velocity="${velocity}"/>
    </joint>
  </xacro:macro>

  <xacro:macro name="fixed_joint" params="name parent child x y z">
    <joint name="${name}" type="fixed">
      <parent link="${parent}"/>
      <child link="${child}"/>
      <origin xyz="${x} ${y} ${z}" rpy="0 0 0"/>
    </joint>
  </xacro:macro>

  <!-- Standard URDF transmission marking an actuated joint; the actuator has the joint's name. -->
  <xacro:macro name="actuated" params="joint">
    <transmission name="${joint}_transmission">
      <type>transmission_interface/SimpleTransmission</type>
      <joint name="${joint}"><hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface></joint>
      <actuator name="${joint}"><mechanicalReduction>1</mechanicalReduction></actuator>
    </transmission>
  </xacro:macro>

  <!-- A transmission whose actuator is a double-acting hydraulic cylinder of the given bore and
       rod diameters [m] (pinleg:hydraulic_cylinder): its chamber pressures and flows. -->
  <xacro:macro name="hydraulic_actuated" params="joint bore rod">
    <transmission name="${joint}_transmission">
      <type>transmission_interface/SimpleTransmission</type>
      <joint name="${joint}"><hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface></joint>
      <actuator name="${joint}">
        <mechanicalReduction>1</mechanicalReduction>
        <pinleg:hydraulic_cylinder xmlns:pinleg="urn:pinleg" bore="${bore}" rod="${rod}"/>
      </actuator>
    </transmission>
  </xacro:macro>

  <!-- A transmission whose actuator drives its joint through a series elastic spring and damper
       (pinleg:series_elastic, seed 004 Eq. 5): F = k (rest + u - q) + b (du - dq), b from the
       damping ratio and the mass (or inertia) the spring moves. -->
  <xacro:macro name="sea_actuated" params="joint stiffness damping_ratio mass rest:=0">
    <transmission name="${joint}_transmission">
      <type>transmission_interface/SimpleTransmission</type>
      <joint name="${joint}"><hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface></joint>
      <actuator name="${joint}">
        <mechanicalReduction>1</mechanicalReduction>
        <pinleg:series_elastic xmlns:pinleg="urn:pinleg" stiffness="${stiffness}"
                               damping_ratio="${damping_ratio}" mass="${mass}" rest="${rest}"/>
      </actuator>
    </transmission>
  </xacro:macro>

  <!-- Cut joint of a loop (Drake / Isaac Sim / RigidBodyDynamics.jl convention). -->
  <xacro:macro name="loop" params="name type link1 x1 y1 z1 link2 x2 y2 z2 axis:='0 1 0'">
    <loop_joint name="${name}" type="${type}">
      <link1 link="${link1}" xyz="${x1} ${y1} ${z1}" rpy="0 0 0"/>
      <link2 link="${link2}" xyz="${x2} ${y2} ${z2}" rpy="0 0 0"/>
      <axis xyz="${axis}"/>
    </loop_joint>
  </xacro:macro>

  <!-- A foot (contact) frame: a fixed massless link at (x, y, z) of its parent. -->
  <xacro:macro name="foot" params="name parent x y z">
    <link name="${name}"/>
    <xacro:fixed_joint name="${name}_fixed" parent="${parent}" child="${name}" x="${x}" y="${y}" z="${z}"/>
    <pinleg:foot link="${name}"/>
  </xacro:macro>

  <xacro:macro name="materials">
    <material name="grey"><color rgba="0.6 0.6 0.65 1"/></material>
    <material name="dark"><color rgba="0.25 0.25 0.3 1"/></material>
    <material name="orange"><color rgba="0.95 0.55 0.1 1"/></material>
    <material name="blue"><color rgba="0.2 0.45 0.85 1"/></material>
    <material name="red"><color rgba="0.85 0.2 0.2 1"/></material>
  </xacro:macro>
</robot>
