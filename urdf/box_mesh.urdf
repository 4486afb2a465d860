<?xml version="1.0"?>
<!--
  The box of box.urdf with a mesh for its collision: meshes/box.stl, the same 50 mm (x) by 50 mm
  (y) by 100 mm (z) box centred on the link frame, as 12 triangles (loaded as one convex hull).
  Same mass and inertia as box.urdf (0.15 kg, uniform), given here rather than computed from the
  mesh. package:// resolves against this file's folder (softfinger/sim/urdf_loader.hpp). SI units.
-->
<robot name="box_mesh">
  <link name="box">
    <inertial>
      <mass value="0.15"/>
      <inertia ixx="1.5625e-4" ixy="0" ixz="0" iyy="1.5625e-4" iyz="0" izz="6.25e-5"/>
    </inertial>
    <collision>
      <geometry><mesh filename="package://softfinger/meshes/box.stl"/></geometry>
    </collision>
  </link>
</robot>
