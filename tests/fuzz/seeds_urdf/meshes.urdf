<?xml version="1.0"?>
<robot name="meshes">
  <link name="base"><collision><geometry><mesh filename="cube.obj"/></geometry></collision></link>
  <link name="tip">
    <collision><geometry><mesh filename="package://meshes/tet.dae" scale="1 2 3"/></geometry></collision>
    <collision><origin xyz="0 0 0.2"/><geometry><mesh filename="package://meshes/box_binary.stl"/></geometry></collision>
  </link>
  <joint name="slide" type="prismatic"><parent link="base"/><child link="tip"/>
    <axis xyz="1 0 0"/><limit lower="0" upper="0.4" effort="1" velocity="0.5"/></joint>
  <link name="tool"><collision><geometry><mesh filename="tet_ascii.stl" scale="0.5 0.5 0.5"/></geometry></collision></link>
  <joint name="tool_joint" type="fixed"><parent link="tip"/><child link="tool"/><origin xyz="0 0 0.1"/></joint>
</robot>
