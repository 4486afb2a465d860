<?xml version="1.0"?>
<!-- Bad input for tests/sim/urdf_loader_test.cpp: the fingertip says radius 0.012 but its collision sphere has 0.01. -->
<robot name="fingertip_radius_mismatch" xmlns:softfinger="urn:softfinger:urdf:1">
  <link name="finger">
    <inertial>
      <mass value="0.05"/>
      <inertia ixx="1e-5" ixy="0" ixz="0" iyy="1e-5" iyz="0" izz="1e-5"/>
    </inertial>
    <collision><geometry><box size="0.02 0.02 0.05"/></geometry></collision>
  </link>
  <joint name="tip_joint" type="fixed">
    <parent link="finger"/>
    <child link="tip"/>
    <origin xyz="0 0 -0.03" rpy="0 0 0"/>
  </joint>
  <link name="tip">
    <inertial>
      <mass value="0.005"/>
      <inertia ixx="2e-7" ixy="0" ixz="0" iyy="2e-7" iyz="0" izz="2e-7"/>
    </inertial>
    <collision><geometry><sphere radius="0.01"/></geometry></collision>
  </link>
  <softfinger:fingertip link="tip" shape="hemisphere" radius="0.012" mu="0.8" k="2" modulus="1e6" poisson="0.5"/>
</robot>
