<?xml version="1.0"?>
<!--
  Planar 2-DOF arm for hand-checked tests of the vpc kinematics (written by this project).
  Both joints turn about z, so the arm moves in the x-y plane of `base`:
    tip = (l1 cos q1 + l2 cos(q1 + q2), l1 sin q1 + l2 sin(q1 + q2), 0), l1 = 0.5, l2 = 0.3,
  and the tip's x axis is (cos(q1 + q2), sin(q1 + q2), 0).
  camera_optical_frame: ROS optical convention, z_optical = +x_tip, x_optical = -y_tip,
  y_optical = -z_tip (rpy = -pi/2 0 -pi/2, URDF R = Rz(yaw) Ry(pitch) Rx(roll)).
-->
<robot name="planar_2dof">
  <link name="base"/>
  <link name="link1"/>
  <link name="link2"/>
  <link name="tip"/>
  <link name="camera_optical_frame"/>

  <joint name="joint1" type="revolute">
    <parent link="base"/>
    <child link="link1"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" effort="10" velocity="2"/>
  </joint>
  <!-- l1 = 0.5 -->
  <joint name="joint2" type="revolute">
    <parent link="link1"/>
    <child link="link2"/>
    <origin xyz="0.5 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" effort="10" velocity="2"/>
  </joint>
  <!-- l2 = 0.3 -->
  <joint name="tip_joint" type="fixed">
    <parent link="link2"/>
    <child link="tip"/>
    <origin xyz="0.3 0 0" rpy="0 0 0"/>
  </joint>
  <joint name="camera_optical_joint" type="fixed">
    <parent link="tip"/>
    <child link="camera_optical_frame"/>
    <origin xyz="0 0 0" rpy="-1.5707963267948966 0 -1.5707963267948966"/>
  </joint>
</robot>
