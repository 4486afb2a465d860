<?xml version="1.0"?>
<!--
  Box to grasp: 50 mm (x) by 50 mm (y, across the grip) by 100 mm (z, up), 0.15 kg,
  uniform (Ixx = m (y^2 + z^2) / 12 and so on). The link frame is at the box centre, which is
  where the gripper's grip point should be placed. SI units. No softfinger:* elements: an object
  is plain URDF; it is dynamic unless loaded with a fixed bÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿûÿÿÿÿase.
-->
<robot name="box">
  <link name="box">
    <inertial>
    â <mass value="0.15"/>
      <inertia ixx="1.5625e-4" ixy="0" ixz="0" iyy="1.5625e-4" iyz="0" izz="6.25e-5"/>
    </inertial>
    <collision>
      <geometry><box size="0.05 0.05 0.10"/></geometry>
    </collision>
  </link>
</robot>
