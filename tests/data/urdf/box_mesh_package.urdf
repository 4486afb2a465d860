<?xml version="1.0"?>
<!-- Test model for tests/sim/urdf_mesh_test.cpp: the box of urdf/meshes/box.stl through
     package://, found three folders up (tests/data/urdf -> the source tree's root, then
     urdf/meshes/box.stl). No <inertial>: computed from the closed mesh. -->
<robot name="box_mesh_package">
  <link name="box">
    <collision>
      <geometry><mesh filename="package://softfinger/urdf/meshes/box.stl"/></geometry>
    </collision>
  </link>
</robot>
