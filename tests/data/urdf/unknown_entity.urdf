<?xml version="1.0"?>
<!-- An '&' that starts no entity reference in a link name on line 7 (& and ; alone, R&D or &AMP;
     would do the same, in a comment they are fine). urdfdom's TinyXML 1 drops the '&' and builds
     a link 'armbase' while the loader's own check reads 'arm&base': refused, naming the line. -->
<robot name="entity">
  <link
      name="arm&base">
    <inertial><mass value="1"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial>
    <collision><geometry><box size="0.1 0.1 0.1"/></geometry></collision>
  </link>
</robot>
