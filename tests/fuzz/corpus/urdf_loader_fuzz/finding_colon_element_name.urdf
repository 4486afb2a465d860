<?xml version="1.0"?>
<!-- An element whose name starts with ':' on line 9 (not namespace-well-formed XML). The loader's
     TinyXML2 check reads <:origin/> as an element; urdfdom's TinyXML 1 takes a '<' followed by
     anything but a letter or '_' as an unknown node and skips it. The two parsers read different
     documents: refused, naming the line, whether or not urdfdom would have used the element. -->
<robot name="colon">
  <link name="bob">
    <inertial>
      <mass value="1"/><:origin xyz="0 0 0.02"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/>
    </inertial>
    <collision><geometry><box size="0.1 0.1 0.1"/></geometry></collision>
  </link>
</robot>
