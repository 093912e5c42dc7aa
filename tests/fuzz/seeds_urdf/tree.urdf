<?xml version="1.0"?>
<robot name="tree">
  <link name="world"/>
  <joint name="w" type="fixed"><parent link="world"/><child link="base"/></joint>
  <link name="base"/>
  <link name="plate"><collision><geometry><sphere radius="0.03"/></geometry></collision></link>
  <joint name="p" type="fixed"><parent link="base"/><child link="plate"/><origin xyz="0.1 0 0"/></joint>
  <link name="l1"/>
  <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <link name="tip"><collision><geometry><box size="0.01 0.02 0.03"/></geometry></collision></link>
  <joint name="f" type="fixed"><parent link="l1"/><child link="tip"/><origin xyz="0 0 0.2" rpy="-1.5707963 0 -1.5707963"/></joint>
  <link name="finger"><collision><geometry><box size="0.01 0.01 0.05"/></geometry></collision></link>
  <joint name="fj" type="prismatic"><parent link="tip"/><child link="finger"/><axis xyz="1 0 0"/>
    <limit lower="0" upper="0.04" effort="1" velocity="1"/></joint>
  <link name="other"/>
  <joint name="o" type="revolute"><parent link="base"/><child link="other"/><axis xyz="0 1 0"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j1"/></joint>
</robot>
