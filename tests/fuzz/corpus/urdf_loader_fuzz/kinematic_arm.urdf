<?xml version="1.0"?>
<!-- Fuzzing seed: kinematic revolute and continuous joints under a fixed base, a dynamic link on
     a passive continuous joint, <dynamics>, <calibration> and <safety_controller> with zeros. -->
<robot name="kinematic_arm" xmlns:softfinger="urn:softfinger:urdf:1">
  <link name="base"/>
  <joint name="yaw" type="revolute">
    <parent link="base"/><child link="upper"/><axis xyz="0 0 1"/>
    <limit lower="-3.14" upper="3.14" effort="5" velocity="2"/>
    <dynamics damping="0" friction="0"/>
    <calibration rising="0" falling="0"/>
    <safety_controller soft_lower_limit="-3" soft_upper_limit="3" k_position="1" k_velocity="1"/>
  </joint>
  <link name="upper">
    <visual><geometry><mesh filename="package://arm/upper.stl" scale="1 1 1"/></geometry></visual>
    <collision><origin xyz="0 0 0.05" rpy="0 0.1 0"/><geometry><box size="0.02 0.02 0.1"/></geometry></collision>
  </link>
  <joint name="spin" type="continuous">
    <parent link="upper"/><child link="wheel"/><origin xyz="0 0 0.1"/><axis xyz="0 1 0"/>
  </joint>
  <link name="wheel">
    <inertial><origin xyz="0 0.001 0" rpy="0.2 0 0"/><mass value="0.2"/>
      <inertia ixx="2e-4" ixy="1e-6" ixz="0" iyy="3e-4" iyz="0" izz="2e-4"/></inertial>
    <collision><geometry><cylinder radius="0.03" length="0.01"/></geometry></collision>
    <collision><origin xyz="0 0 0.02"/><geometry><sphere radius="0.005"/></geometry></collision>
  </link>
  <softfinger:drive joint="yaw" mode="kinematic"/>
</robot>
