<?xml version="1.0"?>
<!-- Bad input for tests/sim/scenario_cli_test.cpp: a box 150 mm across the grip axis (y), wider
     than the open gripper of urdf/ (fingertip surfaces 120 mm apart). SI units. -->
<robot name="object_too_wide">
  <link name="slab">
    <inertial>
      <mass value="0.2"/>
      <inertia ixx="4.1667e-4" ixy="0" ixz="0" iyy="8.3333e-5" iyz="0" izz="4.1667e-4"/>
    </inertial>
    <collision>
      <geometry><box size="0.05 0.15 0.05"/></geometry>
    </collision>
  </link>
</robot>
