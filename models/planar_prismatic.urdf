<?xml version="1.0"?>
<!--
  Planar revolute-prismatic arm, to test prismatic joints in the vpc kinematics (written by this
  project). joint1 turns about z at the origin of `base`; `slide` translates along the rotated x
  axis by q_slide in [0, 0.4]; the tip is 0.3 further along it:
    tip = (q_slide + 0.3) (cos q1, sin q1, 0).
  camera_optical_frame: ROS optical convention, z_optical = +x_tip (rpy = -pi/2 0 -pi/2).
-->
<robot name="planar_prismatic">
  <link name="base"/>
  <link name="link1"/>
  <link name="slider"/>
  <link name="tip"/>
  <link name="camera_optical_frame"/>

  <joint name="joint1" type="revolute">
    <parent link="base"/>
    <child link="link1"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" effort="10" velocity="2"/>
  </joint>
  <joint name="slide" type="prismatic">
    <parent link="link1"/>
    <child link="slider"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="0.4" effort="100" velocity="0.5"/>
  </joint>
  <joint name="tip_joint" type="fixed">
    <parent link="slider"/>
    <child link="tip"/>
    <origin xyz="0.3 0 0" rpy="0 0 0"/>
  </joint>
  <joint name="camera_optical_joint" type="fixed">
    <parent link="tip"/>
    <child link="camera_optical_frame"/>
    <origin xyz="0 0 0" rpy="-1.5707963267948966 0 -1.5707963267948966"/>
  </joint>
</robot>
