<?xml version="1.0"?>
<!-- tests/data/urdf/transmissions.urdf with a mimic multiplier of 1e308: its rotor ratio
     (reduction times multiplier) overflowed to `ratio = inf` in the model (fuzz_urdf, seed 2) -->
<robot name="geared" xmlns:drake="http://drake.mit.edu">
  <link name="base_link"/>
  <link name="l1">
    <inertial><origin xyz="0.2 0 0"/><mass value="2"/><inertia ixx="0.01" iyy="0.03" izz="0.03"/></inertial>
  </link>
  <link name="l2">
    <inertial><origin xyz="0.15 0 0.01"/><mass value="1.5"/><inertia ixx="0.008" iyy="0.02" izz="0.02"/></inertial>
  </link>
  <link name="l3">
    <inertial><origin xyz="0 0 0.05"/><mass value="0.5"/><inertia ixx="0.002" iyy="0.002" izz="0.001"/></inertial>
  </link>
  <link name="finger">
    <inertial><origin xyz="0 0.02 0"/><mass value="0.1"/><inertia ixx="1e-4" iyy="1e-4" izz="1e-4"/></inertial>
  </link>
  <link name="tip"/>
  <joint name="j1" type="revolute">
    <parent link="base_link"/><child link="l1"/>
    <origin xyz="0 0 0.3"/><axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" effort="80" velocity="2"/>
  </joint>
  <joint name="j2" type="revolute">
    <parent link="l1"/><child link="l2"/>
    <origin xyz="0.4 0 0" rpy="1.5707963267948966 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-2" upper="2" effort="40" velocity="2"/>
  </joint>
  <joint name="j3" type="prismatic">
    <parent link="l2"/><child link="l3"/>
    <origin xyz="0.3 0 0"/><axis xyz="1 0 0"/>
    <limit lower="0" upper="0.2" effort="100" velocity="0.5"/>
  </joint>
  <joint name="finger_joint" type="revolute">
    <parent link="l3"/><child link="finger"/>
    <origin xyz="0 0 0.1"/><axis xyz="0 1 0"/>
    <limit lower="-1" upper="1" effort="5" velocity="1"/>
    <mimic joint="j1" multiplier="1e308" offset="0.1"/>
  </joint>
  <joint name="tip_joint" type="fixed">
    <parent link="finger"/><child link="tip"/>
    <origin xyz="0 0.05 0"/>
  </joint>

  <transmission name="j1_trans">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="j1"><hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface></joint>
    <actuator name="j1_motor"><mechanicalReduction>50</mechanicalReduction></actuator>
  </transmission>
  <transmission name="j2_trans">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="j2"><hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface></joint>
    <actuator name="j2_motor">
      <mechanicalReduction>1</mechanicalReduction>
      <drake:gear_ratio value="100"/>
      <drake:rotor_inertia value="2e-4"/>
    </actuator>
  </transmission>
  <transmission name="j3_trans" type="pr2_mechanism_model/SimpleTransmission">
    <actuator name="j3_motor"/>
    <joint name="j3"/>
    <mechanicalReduction>-20</mechanicalReduction>
  </transmission>
  <transmission name="finger_trans">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="finger_joint"/>
    <actuator name="finger_motor">
      <mechanicalReduction>30</mechanicalReduction>
      <drake:rotor_inertia value="1e-4"/>
    </actuator>
  </transmission>
  <transmission name="tip_trans">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="tip_joint"/>
    <actuator name="tip_motor"/>
  </transmission>
  <transmission name="wrist_diff">
    <type>transmission_interface/DifferentialTransmission</type>
    <joint name="j2"/>
    <joint name="j3"/>
    <actuator name="left"/>
    <actuator name="right"/>
  </transmission>
</robot>
