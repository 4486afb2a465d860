<?xml version="1.0"?>
<!--
  Bar whose centre of mass is offset from where it is gripped: 300 mm (x) by 30 mm
  (y, across the grip) by 40 mm (z), 0.2 kg. The link frame is the grip point, at the middle of
  the bar; the geometry is symmetric about it, the mass is not (a weighted bar): the centre of
  mass is the inertial origin, 50 mm along +x by default, so gravity puts a torque of
  m g d = 0.098 N m about the grip axis (y) while the bar is held horizontally.

  Setting the offset: load with UrdfLoadOptions::centre_of_mass = {{"bar", {d, 0, 0}}}
  (sim/include/softfinger/sim/urdf_loader.hpp). That replaces the inertial origin of the link and
  keeps the inertia tensor about the centre of mass (the uniform bar's, m (y^2 + z^2) / 12 and so
  on), so the file stays a valid URDF that check_urdf covers and nothing is generated from text.
  Keep |d| below 0.14 m so that the centre of mass stays inside the bar. SI units.
-->
<robot name="bar">
  <link name="bar">
    <inertial>
      <origin xyz="0.05 0 0" rpy="0 0 0"/>
      <mass value="0.2"/>
      <inertia ixx="4.1667e-5" ixy="0" ixz="0" iyy="1.5267e-3" iyz="0" izz="1.5150e-3"/>
    </inertial>
    <collision>
      <geometry><box size="0.30 0.03 0.04"/></geometry>
    </collision>
  </link>
</robot>
