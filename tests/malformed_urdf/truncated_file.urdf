<?xml version="1.0"?>
<!-- cut short inside an element: roxmltree has no position for this; it was shown at 1:1 -->
<robot name="r">
  <link name="base"/>
  <link name="arm">
    <inertial>
      <mass value="1.5"/>
      <inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.