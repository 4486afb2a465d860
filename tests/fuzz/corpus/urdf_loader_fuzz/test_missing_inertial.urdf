<?xml version="1.0"?>
<!-- Bad input for tests/sim/urdf_loader_test.cpp: link 'body' moves (revolute joint) but has no
     <inertial>. -->
<robot name="missing_inertial">
  <link name="base"/>
  <joint name="hinge" type="revolute">
    <parent link="base"/>
    <child link="body"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/>
  </joint>
  <link name="body">
    <collision><geometry><box size="0.1 0.1 0.1"/></geometry></collision>
  </link>
</robot>
