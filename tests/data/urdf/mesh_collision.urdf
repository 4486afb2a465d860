<?xml version="1.0"?>
<!-- Bad input for tests/sim/urdf_loader_test.cpp: link 'tip' has a mesh collision whose file,
     tip.stl, does not exist (the loader reads STL, OBJ and DAE meshes). -->
<robot name="mesh_collision" xmlns:softfinger="urn:softfinger:urdf:1">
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
    <collision><geometry><mesh filename="tip.stl"/></geometry></collision>
  </link>
  
</robot>
