<?xml version="1.0"?>
<!-- Test model for tests/sim/urdf_mesh_test.cpp: the box of urdf/meshes/box.obj (quads) by a
     path relative to this file, with box.urdf's <inertial>. -->
<robot name="box_obj_mesh">
  <link name="box">
    <inertial>
      <mass value="0.15"/>
      <inertia ixx="1.5625e-4" ixy="0" ixz="0" iyy="1.5625e-4" iyz="0" izz="6.25e-5"/>
    </inertial>
    <collision>
      <geometry><mesh filename="../../../urdf/meshes/box.obj"/></geometry>
    </collision>
  </link>
</robot>
