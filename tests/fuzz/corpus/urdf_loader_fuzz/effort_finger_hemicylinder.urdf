<?xml version="1.0"?>
<!-- Fuzzing seed: a fixed base with an effort-driven prismatic finger whose hemicylinder fingertip
     uses the Hertz contact size and the integrated limit surface, and a second finger coupled by
     a <mimic>. -->
<robot name="effort_finger" xmlns:softfinger="urn:softfinger:urdf:1">
  <link name="base"><collision><geometry><box size="0.1 0.02 0.02"/></geometry></collision></link>
  <joint name="left" type="prismatic">
    <parent link="base"/><child link="left_tip"/>
    <origin xyz="-0.03 0 -0.02" rpy="0 0 0"/><axis xyz="1 0 0"/>
    <limit lower="-0.02" upper="0.02" effort="20" velocity="0.1"/>
  </joint>
  <link name="left_tip">
    <inertial><origin xyz="0 0 0"/><mass value="0.01"/>
      <inertia ixx="1e-6" ixy="0" ixz="0" iyy="1e-6" iyz="0" izz="1e-6"/></inertial>
    <collision><origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.01" length="0.02"/></geometry></collision>
  </link>
  <joint name="right" type="prismatic">
    <parent link="base"/><child link="right_tip"/>
    <origin xyz="0.03 0 -0.02"/><axis xyz="1 0 0"/>
    <limit lower="-0.02" upper="0.02" effort="20" velocity="0.1"/>
    <mimic joint="left" multiplier="-1" offset="0"/>
  </joint>
  <link name="right_tip">
    <inertial><mass value="0.01"/>
      <inertia ixx="1e-6" ixy="0" ixz="0" iyy="1e-6" iyz="0" izz="1e-6"/></inertial>
    <collision><geometry><sphere radius="0.01"/></geometry></collision>
  </link>
  <softfinger:drive joint="left" mode="effort"/>
  <softfinger:drive joint="right" mode="passive"/>
  <softfinger:fingertip link="left_tip" shape="hemicylinder" radius="0.01" length="0.02"
      axis="0 -1 0" mu="0.8" k="2" modulus="1e6" poisson="0.5" limit_surface="integrated"/>
  <softfinger:fingertip link="right_tip" shape="hemisphere" radius="0.01" mu="1" k="4"
      c="0.004" gamma="0.2569"/>
</robot>
