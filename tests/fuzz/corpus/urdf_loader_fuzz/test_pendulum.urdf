<?xml version="1.0"?>
<!-- Good input for tests/sim/urdf_loader_test.cpp: a pendulum on a revolute joint 'hinge' about
     x, with its bob 0.2 m along +y (horizontal at joint position 0), limits [-0.5, 0.5] rad and an
     effort drive (torque setpoint up to 2 N m, motor speed 10 rad/s). Bob: 0.5 kg sphere of radius 0.02 m
     (I = 2/5 m r^2). Load with a fixed base. -->
<robot name="pendulum" xmlns:softfinger="urn:softfinger:urdf:1">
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
  <softfinger:drive joint="hinge" mode="effort"/>
</robot>
