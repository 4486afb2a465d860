<?xml version="1.0"?>
<!-- Bad input for tests/sim/urdf_loader_test.cpp: joint 'second' mimics revolute joint 'first';
     the loader couples prismatic joints only (anything else would be silently uncoupled). -->
<robot name="mimic_revolute">
  <link name="base"/>
  <joint name="first" type="revolute">
    <parent link="base"/>
    <child link="arm_a"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/>
  </joint>
  <link name="arm_a">
    <inertial>
      <mass value="0.1"/>
      <inertia ixx="1e-4" ixy="0" ixz="0" iyy="1e-4" iyz="0" izz="1e-4"/>
    </inertial>
  </link>
  <joint name="second" type="revolute">
    <parent link="base"/>
    <child link="arm_b"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/>
    <mimic joint="first" multiplier="-1" offset="0"/>
  </joint>
  <link name="arm_b">
    <inertial>
      <mass value="0.1"/>
      <inertia ixx="1e-4" ixy="0" ixz="0" iyy="1e-4" iyz="0" izz="1e-4"/>
    </inertial>
  </link>
</robot>
