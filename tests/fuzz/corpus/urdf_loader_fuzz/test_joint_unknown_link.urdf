<?xml version="1.0"?>
<!-- Bad input for tests/sim/urdf_loader_test.cpp: joint 'hinge' names a child link that does
     not exist (urdfdom rejects the tree). -->
<robot name="joint_unknown_link">
  <link name="base"/>
  <joint name="hinge" type="revolute">
    <parent link="base"/>
    <child link="no_such_link"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/>
  </joint>
</robot>
