<?xml version="1.0"?>
<!-- hrcscan: home_q_rad: [0.1, -0.2] -->
<robot name="two">
  <link name="base"/>
  <link name="l1"/>
  <link name="tip"/>
  <joint name="j1" type="revolute">
    <parent link="base"/><child link="l1"/>
    <origin xyz="0 0 0.1" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-3.14" upper="3.14" effort="10" velocity="2"/>
  </joint>
  <joint name="j2" type="revolute">
    <parent link="l1"/><child link="tip"/>
    <origin xyz="0.2 0 0" rpy="0 1.5708 0"/><axis xyz="0 1 0"/>
    <limit lower="-2" upper="2" effort="10" velocity="2"/>
  </joint>
</robot>
