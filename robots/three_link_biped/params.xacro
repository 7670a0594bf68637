<?xml version="1.0"?>
<!-- Three-link planar biped (seed 003): point masses m on each leg at r/2, Mh at the hip,
     Mt on the torso at l from the hip. The seed gives the model but not the numbers; these are
     the classic values of the three-link walker (Grizzle, Abba, Plestan 2001), which the issue
     asks for. -->
<robot xmlns:xacro="http://www.ros.org/wiki/xacro">
  <xacro:property name="tlb_r" value="1.0"/>     <!-- [m] leg length (foot to hip); classic value -->
  <xacro:property name="tlb_l" value="0.5"/>     <!-- [m] hip to torso mass; classic value -->
  <xacro:property name="tlb_m" value="5.0"/>     <!-- [kg] mass of each leg, at r/2; classic value -->
  <xacro:property name="tlb_Mh" value="15.0"/>   <!-- [kg] hip mass; classic value -->
  <xacro:property name="tlb_Mt" value="10.0"/>   <!-- [kg] torso mass; classic value -->
  <xacro:property name="tlb_g" value="9.81"/>    <!-- [m/s^2] gravity -->
  <xacro:property name="tlb_effort" value="500"/> <!-- [N·m] hip torque limit; pinleg design assumption -->
</robot>
