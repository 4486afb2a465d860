<?xml version="1.0"?>
<!-- Bad input for tests/sim/urdf_loader_test.cpp: a joint limit effort that is not a number (urdfdom would drop or misread it; refused before urdfdom reads the file). -->
<robot name="limit_not_a_number" xmlns:softfinger="urn:softfinger:urdf:1">
  <link name="base"/>
  <joint name="hinge" type="revolute">
    <parent link="base"/>
    <child link="bob"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.5" upper="0.5" effort="lots" velocity="10"/>
  </joint>
  <link name="bob">
    <inertial>
      <origin xyz="0 0.2 0" rpy="0 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="8e-5" ixy="0" ixz="0" iyy="8e-5" iyz="0" izz="8e-5"/>
    </inertial>
    <collision>
      <origin xyz="0 0.2 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.02"/></geometry>
    </collision>
  </link>
  <softfinger:drive joint="hinge" mode="effort"/>
</robot>
