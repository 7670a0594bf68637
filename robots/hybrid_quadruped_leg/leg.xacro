<?xml version="1.0"?>
<!-- One hybrid leg (seed 000), hip point O at (ox, oy, oz) of the parent (torso) link.
     Planar stage (hip plate's x-z plane, joint axes +y): the dual rhombus O-F-G-E / G-H-I-J of
     side l (links A-O-F, C-O-E, F-G-J, E-G-H, H-I, J-I; loops cut at G and I; foot I), whose
     cranks OF and OE are rotated by cylinders 2 (pins B, A) and 4 (pins D, C) acting on the
     levers OA and OC; the seed's "five-bar O-A-B-C-D" is this lever-and-cylinder stage.
     Lateral stage (plane x = xl, axes +x): the hip plate swings about the x axis through O (the
     output Q-N of the four-bar M-K-N-Q), driven through the rocker M-K by cylinder 8 (pins R, P).
     Each cylinder is a barrel (pivot joint) and a rod (prismatic, actuated, coordinate = length
     change from the reference length), closed at the rod pin. side = +1 (left) or -1 (right). -->
<robot xmlns:xacro="http://www.ros.org/wiki/xacro" xmlns:pinleg="urn:pinleg">
  <xacro:macro name="cylinder" params="name parent child_link bx by bz px py pz cx cy cz axis_pivot">
    <!-- barrel pin (bx, by, bz) in the parent frame, rod pin (px, py, pz) and the closing pin
         (cx, cy, cz) in the child_link frame; all at the reference posture -->
    <xacro:property name="cl" value="${sqrt((px-bx)**2 + (py-by)**2 + (pz-bz)**2)}"/>
    <xacro:property name="ux" value="${(px-bx)/cl}"/>
    <xacro:property name="uy" value="${(py-by)/cl}"/>
    <xacro:property name="uz" value="${(pz-bz)/cl}"/>
    <xacro:rod_link name="${name}_barrel" m="${hq_m_barrel}" ax="0" ay="0" az="0"
                    bx="${0.6*cl*ux}" by="${0.6*cl*uy}" bz="${0.6*cl*uz}" r="0.03" color="dark"/>
    <xacro:joint name="${name}_pivot" type="revolute" parent="${parent}" child="${name}_barrel"
                 x="${bx}" y="${by}" z="${bz}" axis="${axis_pivot}" lower="${-pi}" upper="${pi}" effort="0" velocity="50"/>
    <xacro:rod_link name="${name}_rod" m="${hq_m_rod}" ax="${0.4*cl*ux}" ay="${0.4*cl*uy}" az="${0.4*cl*uz}"
                    bx="${cl*ux}" by="${cl*uy}" bz="${cl*uz}" r="0.012" color="grey"/>
    <xacro:joint name="${name}" type="prismatic" parent="${name}_barrel" child="${name}_rod" x="0" y="0" z="0"
                 axis="${ux} ${uy} ${uz}" lower="${-hq_stroke}" upper="${hq_stroke}" effort="${hq_force}" velocity="${hq_speed}"/>
    <xacro:hydraulic_actuated joint="${name}" bore="${hq_bore}" rod="${hq_rod}"/>
    <xacro:loop name="${name}_pin" type="revolute" link1="${name}_rod" x1="${cl*ux}" y1="${cl*uy}" z1="${cl*uz}"
                link2="${child_link}" x2="${cx}" y2="${cy}" z2="${cz}" axis="${axis_pivot}"/>
  </xacro:macro>

  <xacro:macro name="hybrid_leg" params="prefix parent ox oy oz side">
    <xacro:property name="l" value="${hq_l}"/>
    <xacro:property name="sT" value="${sin(hq_theta0)}"/>
    <xacro:property name="cT" value="${cos(hq_theta0)}"/>
    <xacro:property name="L" value="${hq_cyl_len}"/>
    <xacro:property name="a" value="${hq_a}"/>
    <!-- planar points relative to O in the hip plate frame (y = 0) -->
    <xacro:property name="xF" value="${-l*sT}"/> <xacro:property name="zF" value="${-l*cT}"/>
    <xacro:property name="xE" value="${l*sT}"/>  <xacro:property name="zE" value="${-l*cT}"/>
    <xacro:property name="zG" value="${-2*l*cT}"/>
    <xacro:property name="xH" value="${-l*sT}"/> <xacro:property name="zH" value="${-3*l*cT}"/>
    <xacro:property name="xJ" value="${l*sT}"/>  <xacro:property name="zJ" value="${-3*l*cT}"/>
    <xacro:property name="zI" value="${-4*l*cT}"/>
    <xacro:property name="xA" value="${a*sT}"/>  <xacro:property name="zA" value="${a*cT}"/>
    <xacro:property name="xC" value="${-a*sT}"/> <xacro:property name="zC" value="${a*cT}"/>
    <xacro:property name="xB" value="${xA - L*cT}"/> <xacro:property name="zB" value="${zA + L*sT}"/>
    <xacro:property name="xD" value="${xC + L*cT}"/> <xacro:property name="zD" value="${zC + L*sT}"/>
    <!-- lateral points relative to O (plane x = xl) -->
    <xacro:property name="xl" value="${hq_xl}"/>
    <xacro:property name="yM" value="${-side*hq_MQ}"/>
    <xacro:property name="zK" value="${hq_MK}"/>
    <xacro:property name="zN" value="${hq_QN}"/>
    <xacro:property name="zP" value="${hq_MP}"/>
    <xacro:property name="yR" value="${yM - side*hq_R_dy}"/>
    <xacro:property name="zR" value="${zP + hq_R_dz}"/>

    <!-- lateral swing of the hip plate about x (the seed's phi) -->
    <link name="${prefix}hip_plate">
      <xacro:rod_inertial m="${hq_m_plate}" ax="${xl}" ay="0" az="${zN}" bx="${xD}" by="0" bz="${zD}" r="0.05"/>
      <xacro:rod_visual ax="${xl}" ay="0" az="${zN}" bx="${xB}" by="0" bz="${zB}" r="0.02" color="blue"/>
      <xacro:rod_visual ax="${xB}" ay="0" az="${zB}" bx="${xD}" by="0" bz="${zD}" r="0.02" color="blue"/>
      <xacro:rod_visual ax="${xl}" ay="0" az="0" bx="0.02" by="0" bz="0" r="0.02" color="blue"/>
    </link>
    <xacro:joint name="${prefix}abad" type="revolute" parent="${parent}" child="${prefix}hip_plate"
                 x="${ox}" y="${oy}" z="${oz}" axis="1 0 0" lower="${-pi/2}" upper="${pi/2}" effort="0" velocity="50"/>

    <!-- dual rhombus -->
    <xacro:rod_link name="${prefix}link_AOF" m="${hq_m_OF}" ax="${xA}" ay="0" az="${zA}" bx="${xF}" by="0" bz="${zF}" r="${hq_r_link}" color="orange"/>
    <xacro:joint name="${prefix}joint_O_F" type="revolute" parent="${prefix}hip_plate" child="${prefix}link_AOF"
                 x="0" y="0" z="0" axis="0 1 0" lower="${-pi}" upper="${pi}" effort="0" velocity="50"/>
    <xacro:rod_link name="${prefix}link_COE" m="${hq_m_OF}" ax="${xC}" ay="0" az="${zC}" bx="${xE}" by="0" bz="${zE}" r="${hq_r_link}" color="orange"/>
    <xacro:joint name="${prefix}joint_O_E" type="revolute" parent="${prefix}hip_plate" child="${prefix}link_COE"
                 x="0" y="0" z="0" axis="0 1 0" lower="${-pi}" upper="${pi}" effort="0" velocity="50"/>
    <xacro:rod_link name="${prefix}link_FGJ" m="${hq_m_FJ}" ax="0" ay="0" az="0" bx="${xJ-xF}" by="0" bz="${zJ-zF}" r="${hq_r_link}"/>
    <xacro:joint name="${prefix}joint_F" type="revolute" parent="${prefix}link_AOF" child="${prefix}link_FGJ"
                 x="${xF}" y="0" z="${zF}" axis="0 1 0" lower="${-pi}" upper="${pi}" effort="0" velocity="50"/>
    <xacro:rod_link name="${prefix}link_EGH" m="${hq_m_FJ}" ax="0" ay="0" az="0" bx="${xH-xE}" by="0" bz="${zH-zE}" r="${hq_r_link}"/>
    <xacro:joint name="${prefix}joint_E" type="revolute" parent="${prefix}link_COE" child="${prefix}link_EGH"
                 x="${xE}" y="0" z="${zE}" axis="0 1 0" lower="${-pi}" upper="${pi}" effort="0" velocity="50"/>
    <xacro:rod_link name="${prefix}link_JI" m="${hq_m_HI}" ax="0" ay="0" az="0" bx="${0-xJ}" by="0" bz="${zI-zJ}" r="${hq_r_link}"/>
    <xacro:joint name="${prefix}joint_J" type="revolute" parent="${prefix}link_FGJ" child="${prefix}link_JI"
                 x="${xJ-xF}" y="0" z="${zJ-zF}" axis="0 1 0" lower="${-pi}" upper="${pi}" effort="0" velocity="50"/>
    <xacro:rod_link name="${prefix}link_HI" m="${hq_m_HI}" ax="0" ay="0" az="0" bx="${0-xH}" by="0" bz="${zI-zH}" r="${hq_r_link}"/>
    <xacro:joint name="${prefix}joint_H" type="revolute" parent="${prefix}link_EGH" child="${prefix}link_HI"
                 x="${xH-xE}" y="0" z="${zH-zE}" axis="0 1 0" lower="${-pi}" upper="${pi}" effort="0" velocity="50"/>
    <xacro:loop name="${prefix}joint_G" type="revolute" link1="${prefix}link_FGJ" x1="${0-xF}" y1="0" z1="${zG-zF}"
                link2="${prefix}link_EGH" x2="${0-xE}" y2="0" z2="${zG-zE}" axis="0 1 0"/>
    <xacro:loop name="${prefix}joint_I" type="revolute" link1="${prefix}link_JI" x1="${0-xJ}" y1="0" z1="${zI-zJ}"
                link2="${prefix}link_HI" x2="${0-xH}" y2="0" z2="${zI-zH}" axis="0 1 0"/>
    <xacro:foot name="${prefix}foot" parent="${prefix}link_JI" x="${0-xJ}" y="0" z="${zI-zJ}"/>

    <!-- cylinders 2 (upper planar) and 4 (lower planar) on the levers -->
    <xacro:cylinder name="${prefix}cyl2" parent="${prefix}hip_plate" child_link="${prefix}link_AOF"
                    bx="${xB}" by="0" bz="${zB}" px="${xA}" py="0" pz="${zA}" cx="${xA}" cy="0" cz="${zA}" axis_pivot="0 1 0"/>
    <xacro:cylinder name="${prefix}cyl4" parent="${prefix}hip_plate" child_link="${prefix}link_COE"
                    bx="${xD}" by="0" bz="${zD}" px="${xC}" py="0" pz="${zC}" cx="${xC}" cy="0" cz="${zC}" axis_pivot="0 1 0"/>

    <!-- lateral four-bar M-K-N-Q and cylinder 8 -->
    <xacro:rod_link name="${prefix}lat_rocker" m="${hq_m_rocker}" ax="0" ay="0" az="0" bx="0" by="0" bz="${zK}" r="${hq_r_link}" color="orange"/>
    <xacro:joint name="${prefix}joint_M" type="revolute" parent="${parent}" child="${prefix}lat_rocker"
                 x="${ox+xl}" y="${oy+yM}" z="${oz}" axis="1 0 0" lower="${-pi}" upper="${pi}" effort="0" velocity="50"/>
    <xacro:rod_link name="${prefix}lat_coupler" m="${hq_m_coupler}" ax="0" ay="0" az="0" bx="0" by="${0-yM}" bz="${zN-zK}" r="${hq_r_link}"/>
    <xacro:joint name="${prefix}joint_K" type="revolute" parent="${prefix}lat_rocker" child="${prefix}lat_coupler"
                 x="0" y="0" z="${zK}" axis="1 0 0" lower="${-pi}" upper="${pi}" effort="0" velocity="50"/>
    <xacro:loop name="${prefix}joint_N" type="revolute" link1="${prefix}lat_coupler" x1="0" y1="${0-yM}" z1="${zN-zK}"
                link2="${prefix}hip_plate" x2="${xl}" y2="0" z2="${zN}" axis="1 0 0"/>
    <xacro:cylinder name="${prefix}cyl8" parent="${parent}" child_link="${prefix}lat_rocker"
                    bx="${ox+xl}" by="${oy+yR}" bz="${oz+zR}" px="${ox+xl}" py="${oy+yM}" pz="${oz+zP}"
                    cx="0" cy="0" cz="${zP}" axis_pivot="1 0 0"/>
  </xacro:macro>
</robot>
