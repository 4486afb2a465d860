<?xml version="1.0"?>
<!-- Test model for tests/sim/urdf_mesh_test.cpp: the concave mug of urdf/meshes/mug.obj (a
     thick-walled open cup, its frame at the centre of its underside, axis z), by a path relative
     to this file. No <inertial>: mass and inertia come from the closed mesh at the loader's
     mesh_density. -->
<robot name="mug_mesh">
  <link name="mug">
    <collision>
      <geometry><mesh filename="../../../urdf/meshes/mug.obj"/></geometry>
    </collision>
  </link>
</robot>
