<?xml version="1.0"?>
<!-- a chain of mimics whose multipliers multiply beyond f64: the model said rz(inf*shoulder) -->
<robot name="r">
  <link name="base"/>
  <link name="a"/>
  <link name="b"/>
  <link name="c"/>
  <joint name="shoulder" type="revolute">
    <parent link="base"/>
    <child link="a"/>
    <axis xyz="0 0 1"/>
  </joint>
  <joint name="elbow" type="revolute">
    <parent link="a"/>
    <child link="b"/>
    <axis xyz="0 0 1"/>
    <mimic joint="shoulder" multiplier="1e200"/>
  </joint>
  <joint name="wrist" type="revolute">
    <parent link="b"/>
    <child link="c"/>
    <axis xyz="0 0 1"/>
    <mimic joint="elbow" multiplier="1e200"/>
  </joint>
</robot>
