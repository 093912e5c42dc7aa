<?xml version="1.0"?>
<robot name="shapes">
  <link name="base"><collision><origin xyz="0 0 0.05"/><geometry><box size="0.2 0.4 0.1"/></geometry></collision></link>
  <link name="upper">
    <collision><origin xyz="0 0 0.15" rpy="0 1.57 0"/><geometry><cylinder radius="0.04" length="0.3"/></geometry></collision>
    <collision name="knob"><geometry><sphere radius="0.05"/></geometry></collision>
  </link>
  <joint name="shoulder" type="revolute"><parent link="base"/><child link="upper"/>
    <origin xyz="0 0 0.1"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="housing"><collision><origin xyz="0.01 0 0"/><geometry><mesh filename="box_binary.stl" scale="2 2 2"/></geometry></collision></link>
  <joint name="housing_joint" type="fixed"><parent link="upper"/><child link="housing"/><origin xyz="0 0.05 0.1" rpy="0.3 0 0"/></joint>
  <link name="tip"><collision><geometry><mesh filename="package://meshes/tet_ascii.stl"/></geometry></collision></link>
  <joint name="elbow" type="continuous"><parent link="upper"/><child link="tip"/>
    <origin xyz="0 0 0.3"/><axis xyz="0 1 0"/></joint>
</robot>
