<?xml version="1.0"?>
<!-- A '<' followed by a space on line 8. The loader's TinyXML2 check reads "< axis .../>" as the
     joint's axis, urdfdom's TinyXML 1 as text, and builds the joint with its default axis (x, not
     z) without a message: refused, naming the line. -->
<robot name="slider">
  <link name="base"/>
  <joint name="lift" type="prismatic"><parent link="base"/><child link="carriage"/>
   < axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="10" velocity="1"/>
  </joint>
  <link name="carriage">
    <inertial><mass value="1"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial>
  </link>
</robot>
