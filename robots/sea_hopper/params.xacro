<?xml version="1.0"?>
<!-- SEA hopper (seed 004, Remy, Buffinton, Siegwart), Table I: normalised by the total mass m0,
     the uncompressed leg length l0 and gravity g. The SI variant scales them to the seed's
     prototype (m0 = 5 kg, l0 = 0.4 m). Interpretation (the seed's Fig. 1 is not in the text):
     the main body's centre of mass is at the hip; l2 is the distance from the hip to the upper
     leg's centre of mass, l3 from the foot centre to the lower leg's centre of mass. -->
<robot xmlns:xacro="http://www.ros.org/wiki/xacro">
  <xacro:arg name="units" default="normalised"/>
  <xacro:arg name="dims" default="2"/>
  <xacro:property name="sea_planar" value="${'$(arg dims)' == '2'}"/>  <!-- [1] 1 for the planar (x, z, pitch, hip, leg) model, 0 for the seed's 1-D one (dims:=1: x, pitch and hip fixed, body and upper leg lumped) -->
  <xacro:property name="sea_si" value="${'$(arg units)' == 'si'}"/>   <!-- [1] 1 for the SI prototype variant (xacro arg units:=si), 0 normalised -->
  <xacro:property name="sea_m0" value="${5.0 if sea_si else 1.0}"/>   <!-- [kg] total mass; prototype 5 kg (seed), 1 when normalised -->
  <xacro:property name="sea_l0" value="${0.4 if sea_si else 1.0}"/>   <!-- [m] uncompressed leg length; prototype 0.4 m (seed), 1 when normalised -->
  <xacro:property name="sea_g" value="${9.81 if sea_si else 1.0}"/>   <!-- [m/s^2] gravity; 1 when normalised -->
  <xacro:property name="sea_m1" value="${0.85*sea_m0}"/>       <!-- [kg] main body, Table I -->
  <xacro:property name="sea_m2" value="${0.1*sea_m0}"/>        <!-- [kg] upper leg, Table I -->
  <xacro:property name="sea_m3" value="${0.05*sea_m0}"/>       <!-- [kg] lower leg (foot), Table I -->
  <xacro:property name="sea_j1" value="${0.4*sea_m0*sea_l0**2}"/>    <!-- [kg·m^2] main body, Table I -->
  <xacro:property name="sea_j2" value="${0.002*sea_m0*sea_l0**2}"/>  <!-- [kg·m^2] upper leg, Table I -->
  <xacro:property name="sea_j3" value="${0.002*sea_m0*sea_l0**2}"/>  <!-- [kg·m^2] lower leg, Table I -->
  <xacro:property name="sea_l2" value="${0.25*sea_l0}"/>       <!-- [m] hip to upper-leg CoM, Table I -->
  <xacro:property name="sea_l3" value="${0.25*sea_l0}"/>       <!-- [m] foot centre to lower-leg CoM, Table I -->
  <xacro:property name="sea_rfoot" value="${0.05*sea_l0}"/>    <!-- [m] foot radius, Table I -->
  <xacro:property name="sea_kl" value="${10*sea_m0*sea_g/sea_l0}"/>  <!-- [N/m] leg spring stiffness, Table I -->
  <xacro:property name="sea_zeta_l" value="0.2"/>              <!-- [1] leg spring damping ratio, Table I -->
  <xacro:property name="sea_ka" value="${5*sea_m0*sea_g*sea_l0}"/>   <!-- [N·m/rad] hip spring stiffness, Table I -->
  <xacro:property name="sea_zeta_a" value="0.2"/>              <!-- [1] hip spring damping ratio, Table I -->
  <xacro:property name="sea_leg_mass" value="${sea_m3}"/>       <!-- [kg] mass the leg spring's damping ratio refers to: the distal segment the spring is attached to (the lower leg); pinleg's reading, the seed does not say. It reproduces the seed's thermal/mechanical 15 % and c_el = c_mech + 55 % (the seed004 study, which also runs the whole-robot reading m0) -->
  <xacro:property name="sea_leg_inertia" value="${sea_j2 + sea_m2*sea_l2**2 + sea_j3 + sea_m3*(sea_l0 - sea_l3)**2}"/>  <!-- [kg·m^2] inertia the hip spring's damping ratio refers to: the leg about the hip; pinleg interpretation -->
  <xacro:property name="sea_stroke" value="${0.5*sea_l0}"/>    <!-- [m] leg compression limit; pinleg design assumption -->
  <xacro:property name="sea_hip_range" value="${pi/2}"/>       <!-- [rad] hip angle limit; pinleg design assumption -->
  <xacro:property name="sea_force" value="${10*sea_m0*sea_g}"/>      <!-- [N] leg force limit (10 body weights); pinleg design assumption -->
  <xacro:property name="sea_torque" value="${5*sea_m0*sea_g*sea_l0}"/> <!-- [N·m] hip torque limit; pinleg design assumption -->
</robot>
