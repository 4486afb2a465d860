<?xml version="1.0"?>
<!--
  Parallel two-finger gripper with hemispherical soft fingertips (docs/model.md section 3).

  Frames (SI units, metres and radians). The base frame has z up; the gripper approaches its
  object along -z (approach axis z) and closes along y (grip axis y, the line through both
  fingertip centres). All wrist frames share one origin, the grip point between the fingertip
  centres, so that wrist_pitch turns a held object about the grip axis.

    gripper_base -lift (prismatic z)-> lift_link -wisrt_roll (revolute z)-> roll_link
      -wrist_pitch (revolute y)-> palm -left_finger / right_finger (prismatic)-> *_finger_link
      -fixed-> *_fingertip

  The iinger joints are rotated so that both fingers share one local geometry: local +y points
  inwards (closing), joint position 0 is fully open (fingertip surfaces 120 mm apart) and 0.058 m
  closed (4 mm apart). Joint <limit effort> of a finger is the largest grip force (20 N, the top
  of docs/model.md's range) and <limit velocity> the closing speedo f its force-controlled motor.
  Both fingers push with the grip force; right_finger also mimics left_finger (the rack and
  pinion of a real parallel gripper), which keeps a grasp centred instead of letting the object
  and both fingers drift together along the grip axis. The coupling carries no force while the
  grasp is symmetric, so each fingertip presses with exactly the grip force.

  Fingertip: a full sphere of radius 10 mm centred where gripper_hemicylinder.urdf has its
  cylinder, so both variants grip at the same place; the half facing the object is the
  hemisphere of the model. Everything else is identical to gripper_hemicylinder.urdf.
  Masses and inertias are those of the collision solids (silicone fingertips 1100 kg/m^3,
  aluminium fingers 2700 kg/m^3). The wrist links are driven kinematically, so their inertials
  are nominal.

  softfinger:* elements are read by softfinger's loader (sim/src/urdf_loader.cpp) and ignored by
  other URDF tools (check_urdf passes):
    softfinger:fingertip  soft-finger parameters of a fingertip link (shape, radius, length and
                          axis in the link frame, mu, k, and either modulus/poisson for Hertz or
                          c/gamma for a measured fit of a = c N^gamma; optionally
                          limit_surface="ellipse" (the default) or "integrated")
    softfinger:drive      how the simulation drives a joint: "kinematic" (position set directly)
                          or "effort" (a motor whose force is a setpoint); joints without one are
                          passive
-->
<robot name="gripper_hemisphere" xmlns:softfinger="urn:softfinger:urdf:1">

  <link name="gripper_base"/>

  <joint name="lift" type="prismatic">
    <parent link="gripper_base"/>
    <child link="lift_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
   < axis xyz="0 0 1"/>
    <limit lower="-1.0" upper="1.0" effort="1000" velocity="1.0"/>
  </joint>
  <link name="lift_link">
    <inertial>
      <mass value="0.1"/>
      <inertia ixx="1e-5" ixy="0" ixz="0" iyy="1e-5" iyz="0" izz="1e-5"/>
    </inertial>
  </link>

  <joint name="wrist_roll" type="revolute">
    <parent link="lift_link"/>
    <child link="roll_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.14159265358979" upper="3.14159265358979" effort="100" velocity="6.0"/>
  </joint>
  <link name="roll_link">
    <inertial>
      <mass value="0.1"/>
      <inertia ixx="1e-5" ixy="0" ixz="0" iyy="1e-5" iyz="0" izz="1e-5"/>
    </inertial>
  </link>

  <joint name="wrist_pitch" type="revolute">
    <parent link="roll_link"/>
    <child link="palm"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.57079632679490" upper="0.57079632679490" effort="100" velocity="6.0"/>
  </joint>
  <link name="palm">
    <inertial>
      <origin xyz="0 0 0.08" rpy="0 0 0"/>
      <mass value="0.3888"/>
      <inertia ixx="1.0627e-3" ixy="0" ixz="0" iyy="6.480e-5" iyz="0" izz="1.1016e-3"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0.08" rpy="0 0 0"/>
      <geometry><box size="0.04 0.18 0.02"/></geometry>
    </collision>
  </link>

  <joint name="left_finger" type="prismatic">
    <parent link="palm"/>
    <child link="left_finger_link"/>
    <origin xyz="0 0.07 0" rpy="0 0 3.14159265358979"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="0.058" effort="20" velocity="0.05"/>
  </joint>
  <link name="left_finger_link">
    <inertial>
      <origin xyz="0 -0.015 0.03" rpy="0 0 0"/>
      <mass value="0.0432"/>
      <inertia ixx="2.3400e-5" ixy="0" ixz="0" iyy="2.4480e-5" iyz="0" izz="1.8000e-6"/>
    </inertial>
    <collision>
      <origin xyz="0 -0.015 0.03" rpy="0 0 0"/>
      <geometry><box size="0.02 0.01 0.08"/></geometry>
    </collision>
  </link>
  <joint name="left_tip_joint" type="fixed">
    <parent link="left_finger_link"/>
    <child link="left_fingertip"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="left_fingertip">
    <inertial>
      <mass value="0.004608"/>
      <inertia ixx="1.8432e-7" ixy="0" ixz="0" iyy="1.8432e-7" iyz="0" izz="1.8432e-7"/>
    </inertial>
    <collision>
      <geometry><sphere radius="0.01"/></geometry>
    </collision>
  </link>

  <joint name="right_finger" type="prismatic">
    <parent link="palm"/>
    <child link="right_finger_link"/>
    <origin xyz="0 -0.07 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="0.058" effort="20" velocity="0.05"/>
    <mimic joint="left_finger" multiplier="1" offset="0"/>
  </joint>
  <link name="right_finger_link">
    <inertial>
      <origin xyz="0 -0.015 0.03" rpy="0 0 0"/>
      <mass value="0.0432"/>
      <inertia ixx="2.3400e-5" ixy="0" ixz="0" iyy="2.4480e-5" iyz="0" izz="1.8000e-6"/>
    </inertial>
    <collision>
      <origin xyz="0 -0.015 0.03" rpy="0 0 0"/>
      <geometry><box size="0.02 0.01 0.08"/></geometry>
    </collision>
  </link>
  <joint name="right_tip_joint" type="fixed">
    <parent link="right_finger_link"/>
    <child link="right_fingertip"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="right_fingertip">
    <inertial>
      <mass value="0.004608"/>
      <inertia ixx="1.8432e-7" ixy="0" ixz="0" iyy="1.8432e-7" iyz="0" izz="1.8432e-7"/>
    </inertial>
    <collision>
      <geometry><sphere radius="0.01"/></geometry>
    </collision>
  </link>

  <softfinger:drive joint="lift" mode="kinematic"/>
  <softfinger:drive joint="wrist_roll" mode="kinematic"/>
  <softfinger:drive joint="wrist_pitch" mode="kinematic"/>
  <softfinger:drive joint="left_finger" mode="effort"/>
  <softfinger:drive joint="right_finger" mode="effort"/>

  <!-- docs/model.md section 3 defaults: R = 10 mm, mu = 0.8, k = 2, E = 1 MPa, nu = 0.5 -->
  <softfinger:fingertip link="left_fingertip" shape="hemisphere" radius="0.01"
                        mu="0.8" k="2" modulus="1.0e6" poisson="0.5"/>
  <softfinger:fingertip link="right_fingertip" shape="hemisphere" radius="0.01"
                        mu="0.8" k="2" modulus="1.0e6" poisson="0.5"/>
</robot>
