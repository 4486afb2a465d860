<?xml version="1.0"?>
<!-- A byte that is not UTF-8 (0xDA) in front of <origin> on line 9. urdfdom's TinyXML 1 would
     take it and the '<' as one character and build the box without its origin (0.5 m off, no
     message), while the loader's own check reads the element: refused, naming the line. -->
<robot name="box_with_an_offset_collision">
  <link name="box">
    <inertial><mass value="1"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial>
    <collision>
      Ú<origin xyz="0 0 0.5" rpy="0 0 0"/>
      <geometry><box size="0.1 0.1 0.1"/></geometry>
    </collision>
  </link>
</robot>
