<?xml version="1.0"?>
<!-- Fuzzing finding (urdf_loader_fuzz): the byte 0xDA before <origin> below is not valid UTF-8.
     TinyXML 1 (urdfdom) takes it with the next byte, '<', as one character, so it never sees the
     <origin> element: urdfdom puts the collision box at the link origin, silently. TinyXML2 (the
     loader's check) skips the byte and checks the <origin>. UrdfModel::load accepts the file and
     builds a box 0.5 m away from where the file puts it. -->
<robot name="box_with_an_offset_collision">
  <link name="box">
    <inertial><mass value="1"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial>
    <collision>
      Ú<origin xyz="0 0 0.5" rpy="0 0 0"/>
      <geometry><box size="0.1 0.1 0.1"/></geometry>
    </collision>
  </link>
</robot>
