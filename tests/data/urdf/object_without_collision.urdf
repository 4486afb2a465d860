<?xml version="1.0"?>
<!-- Bad input for tests/sim/scenario_cli_test.cpp: an object link with mass but no <collision>:
     nothing for the fingertips to close on. -->
<robot name="object_without_collision">
  <link name="ghost">
    <inertial>
      <mass value="0.1"/>
      <inertia ixx="1e-4" ixy="0" ixz="0" iyy="1e-4" iyz="0" izz="1e-4"/>
    </inertial>
  </link>
</robot>
