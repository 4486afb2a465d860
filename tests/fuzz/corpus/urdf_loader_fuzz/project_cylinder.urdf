<?xml version="1.0"?>
<!--
  Upright cylinder to grasp: radius 25 mm, height 100 mm along z, 0.2 kg, uniform
  (Ixx = Iyy = m (3 r^2 + h^2) / 12, Izz = m r^2 / 2). The link frame is at the centre. With the
  hemicylinder gripper both axes are vertical, so the fingertip meets it along a line. SI units.
-->
<robot name="cylinder">
  <link name="cylinder">
    <inertial>
      <mass value="0.2"/>
      <inertia ixx="1.9792e-4" ixy="0" ixz="0" iyy="1.9792e-4" iyz="0" izz="6.25e-5"/>
    </inertial>
    <collision>
      <geometry><cylinder radius="0.025" length="0.10"/></geometry>
    </collision>
  </link>
</robot>
