<?xml version="1.0"?>
<!-- Hybrid serial-parallel quadruped leg (seed 000). The seed gives the topology (five-bar
     O-A-B-C-D driving the dual-rhombus O-F-G-E / G-H-I-J, lateral four-bar M-K-N-Q, three
     servo-hydraulic cylinders) and the foot formula p = 4 l cos(theta) (...), but no dimensions
     or masses: every number here is a pinleg design assumption for a ~220 kg hydraulic
     quadruped carrying 1200 N per stance leg (the seed's load). -->
<robot xmlns:xacro="http://www.ros.org/wiki/xacro">
  <xacro:property name="hq_l" value="0.15"/>          <!-- [m] rhombus side l; assumption -->
  <xacro:property name="hq_theta0" value="${radians(40)}"/> <!-- [rad] reference half rhombus angle theta; assumption -->
  <xacro:property name="hq_a" value="0.08"/>          <!-- [m] lever OA (on OF) and OC (on OE) beyond O; assumption -->
  <xacro:property name="hq_cyl_len" value="0.25"/>    <!-- [m] pin-to-pin length of cylinders 2 and 4 at the reference posture; assumption -->
  <xacro:property name="hq_stroke" value="0.05"/>     <!-- [m] stroke of every cylinder each way from the reference length; assumption -->
  <xacro:property name="hq_xl" value="-0.10"/>        <!-- [m] x of the plane of the lateral four-bar (behind O); assumption -->
  <xacro:property name="hq_QN" value="0.10"/>         <!-- [m] four-bar output arm Q-N on the hip plate (Q on the swing axis); assumption -->
  <xacro:property name="hq_MQ" value="0.10"/>         <!-- [m] four-bar ground link M-Q; assumption -->
  <xacro:property name="hq_MK" value="0.12"/>         <!-- [m] four-bar input rocker M-K; assumption -->
  <xacro:property name="hq_MP" value="0.10"/>         <!-- [m] cylinder 8 rod pin P on the rocker, from M; assumption -->
  <xacro:property name="hq_R_dy" value="0.20"/>       <!-- [m] cylinder 8 barrel pin R, inboard of P; assumption -->
  <xacro:property name="hq_R_dz" value="-0.02"/>      <!-- [m] cylinder 8 barrel pin R, below P; assumption -->
  <xacro:property name="hq_m_plate" value="3.0"/>     <!-- [kg] hip plate; assumption -->
  <xacro:property name="hq_m_OF" value="0.6"/>        <!-- [kg] each of links A-O-F and C-O-E; assumption -->
  <xacro:property name="hq_m_FJ" value="0.8"/>        <!-- [kg] each of links F-G-J and E-G-H; assumption -->
  <xacro:property name="hq_m_HI" value="0.4"/>        <!-- [kg] each of links H-I and J-I; assumption -->
  <xacro:property name="hq_m_barrel" value="1.5"/>    <!-- [kg] each cylinder barrel; assumption -->
  <xacro:property name="hq_m_rod" value="0.8"/>       <!-- [kg] each cylinder rod and piston; assumption -->
  <xacro:property name="hq_m_rocker" value="0.6"/>    <!-- [kg] four-bar rocker M-K; assumption -->
  <xacro:property name="hq_m_coupler" value="0.5"/>   <!-- [kg] four-bar coupler K-N; assumption -->
  <xacro:property name="hq_r_link" value="0.015"/>    <!-- [m] link radius (inertia, visuals); assumption -->
  <xacro:property name="hq_force" value="20000"/>     <!-- [N] cylinder force limit (21 MPa on a 35 mm bore); assumption -->
  <xacro:property name="hq_speed" value="0.5"/>       <!-- [m/s] cylinder speed limit; assumption -->
  <xacro:property name="hq_bore" value="0.035"/>      <!-- [m] cylinder bore (the force limit's); assumption -->
  <xacro:property name="hq_rod" value="0.020"/>       <!-- [m] cylinder rod diameter; assumption -->
  <xacro:property name="hq_m_body" value="150"/>      <!-- [kg] quadruped body with payload; assumption -->
  <xacro:property name="hq_hip_x" value="0.45"/>      <!-- [m] half distance between front and hind hips; assumption -->
  <xacro:property name="hq_hip_y" value="0.20"/>      <!-- [m] half distance between left and right hips; assumption -->
</robot>
