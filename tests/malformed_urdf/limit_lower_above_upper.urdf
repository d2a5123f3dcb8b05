<?xml version="1.0"?>
<!-- lower above upper: the range was dropped without a word (lower = upper means none) -->
<robot name="r">
  <link name="base"/>
  <link name="arm"/>
  <joint name="shoulder" type="revolute">
    <parent link="base"/>
    <child link="arm"/>
    <axis xyz="0 0 1"/>
    <limit lower="1.5" upper="-1.5" effort="10" velocity="2"/>
  </joint>
</robot>
