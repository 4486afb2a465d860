<?xml version="1.0"?>
<!-- Bad input for tests/sim/urdf_loader_test.cpp: joint 'float' is floating, a type the loader
     does not support. -->
<robot name="floating_joint">
  <link name="base"/>
  <joint name="float" type="floating">
    <parent link="base"/>
    <child link="body"/>
  </joint>
  <link name="body">
    <inertial>
      <mass value="0.1"/>
      <inertia ixx="1e-4" ixy="0" ixz="0" iyy="1e-4" iyz="0" izz="1e-4"/>
    </inertial>
  </link>
</robot>
