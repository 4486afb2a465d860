<?xml version="1.0"?>
<!-- Test object for tests/sim/urdf_mesh_test.cpp: the box of urdf/box.urdf (50 x 50 x 100 mm,
     0.15 kg in all) as two links on a fixed joint, a body (the root, 80 mm tall, 0.12 kg) and a
     lid on top of it (20 mm, 0.03 kg), each uniform (Ixx = m (y^2 + z^2) / 12 and so on). The
     whole centre of mass is at the root's origin, 10 mm above the body's own centre. SI units. -->
<robot name="box_two_links">
  <link name="body">
    <inertial>
      <origin xyz="0 0 -0.01" rpy="0 0 0"/>
      <mass value="0.12"/>
      <inertia ixx="8.9e-5" ixy="0" ixz="0" iyy="8.9e-5" iyz="0" izz="5e-5"/>
    </inertial>
    <collision>
      <origin xyz="0 0 -0.01" rpy="0 0 0"/>
      <geometry><box size="0.05 0.05 0.08"/></geometry>
    </collision>
  </link>
  <joint name="lid_joint" type="fixed">
    <parent link="body"/>
    <child link="lid"/>
    <origin xyz="0 0 0.04" rpy="0 0 0"/>
  </joint>
  <link name="lid">
    <inertial>
      <mass value="0.03"/>
      <inertia ixx="7.25e-6" ixy="0" ixz="0" iyy="7.25e-6" iyz="0" izz="1.25e-5"/>
    </inertial>
    <collision>
      <geometry><box size="0.05 0.05 0.02"/></geometry>
    </collision>
  </link>
</robot>
