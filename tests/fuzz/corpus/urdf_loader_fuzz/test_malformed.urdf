<?xml version="1.0"?>
<!-- Bad input for tests/sim/urdf_loader_test.cpp: not well-formed XML (the <link> on line 5
     is closed by </robot>). -->
<robot name="malformed">
  <link name="body">
</robot>
