<?xml version="1.0"?>
<!-- Bad input for tests/sim/urdf_loader_test.cpp: links 'a' and 'b' each the child of the other (a joint cycle) (urdfdom would drop or misread it; refused before urdfdom reads the file). -->
<robot name="joint_cycle" xmlns:softfinger="urn:softfinger:urdf:1">
  <link name="base"/>
  <joint name="hinge" type="revolute">
    <parent link="base"/>
    <child link="bob"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.5" upper="0.5" effort="2" velocity="10"/>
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
  <link name="a"/>
  <link name="b"/>
  <joint name="a_to_b" type="fixed"><parent link="a"/><child link="b"/></joint>
  <joint name="b_to_a" type="fixed"><parent link="b"/><child link="a"/></joint>
  <softfinger:drive joint="hinge" mode="effort"/>
</robot>
