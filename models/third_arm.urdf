<?xml version="1.0"?>
<!--
  A third, small 3-DOF arm (prefix c_) for tests with three arms sharing the PR2 workspace. Written
  by this project: it is not part of the PR2. Standalone URDF rooted at torso_lift_link (the frame of
  models/pr2_arms.urdf: x forward, y left, z up, origin midway between the PR2 shoulder pan axes).
  Mounted 0.45 m above that origin, on the mid-plane, reaching forward along +x:
    c_yaw_joint (z) -> 0.3 -> c_shoulder_pitch_joint (y) -> 0.3 -> c_elbow_pitch_joint (y)
    -> 0.15 -> c_gripper_tool_frame.
  At q = 0 the arm is a straight horizontal line; pitch + tips it down (as the PR2 lift), and the
  tool frame is at (0.75, 0, 0.45). Every limit holds q = 0 strictly inside.
  c_camera_optical_frame: ROS optical convention, z_optical = +x_tool, x_optical = -y_tool,
  y_optical = -z_tool (rpy = -pi/2 0 -pi/2).
  Collision shapes (this arm's own, small): a cylinder for each motor, on its joint axis, and one along
  each link (radius 0.035, 0.03, 0.025 m); the lowest is 0.4 m above the origin, clear of the PR2 torso
  of models/pr2_arms.urdf (top at 0.3145 m). Inertia: 1.2, 1.0, 0.5 kg, solid cylinders along the links.
  The torso itself is modelled in models/pr2_arms.urdf only.
-->
<robot name="third_arm">
  <link name="torso_lift_link"/>
  <link name="c_yaw_link">
    <inertial>  <!-- 1.2 kg; solid cylinder r = 0.035, length 0.3 along x -->
      <mass value="1.2"/>
      <origin xyz="0.15 0 0" rpy="0 0 0"/>
      <inertia ixx="0.000735" ixy="0" ixz="0" iyy="0.009367" iyz="0" izz="0.009367"/>
    </inertial>
    <collision>  <!-- yaw motor, about the yaw axis -->
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.05" length="0.1"/></geometry>
    </collision>
    <collision>  <!-- link to the shoulder -->
      <origin xyz="0.15 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.035" length="0.3"/></geometry>
    </collision>
  </link>
  <link name="c_upper_link">
    <inertial>  <!-- 1 kg; solid cylinder r = 0.03, length 0.3 along x -->
      <mass value="1"/>
      <origin xyz="0.15 0 0" rpy="0 0 0"/>
      <inertia ixx="0.00045" ixy="0" ixz="0" iyy="0.007725" iyz="0" izz="0.007725"/>
    </inertial>
    <collision>  <!-- shoulder motor, about the pitch axis -->
      <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.045" length="0.09"/></geometry>
    </collision>
    <collision>  <!-- upper link -->
      <origin xyz="0.15 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.03" length="0.3"/></geometry>
    </collision>
  </link>
  <link name="c_fore_link">
    <inertial>  <!-- 0.5 kg; solid cylinder r = 0.025, length 0.15 along x -->
      <mass value="0.5"/>
      <origin xyz="0.075 0 0" rpy="0 0 0"/>
      <inertia ixx="0.0001563" ixy="0" ixz="0" iyy="0.001016" iyz="0" izz="0.001016"/>
    </inertial>
    <collision>  <!-- elbow motor, about the pitch axis -->
      <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.035" length="0.07"/></geometry>
    </collision>
    <collision>  <!-- forearm to the tool frame -->
      <origin xyz="0.075 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.025" length="0.15"/></geometry>
    </collision>
  </link>
  <link name="c_gripper_tool_frame"/>
  <link name="c_camera_optical_frame"/>

  <joint name="c_yaw_joint" type="revolute">
    <parent link="torso_lift_link"/>
    <child link="c_yaw_link"/>
    <origin xyz="0.0 0.0 0.45" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.5" upper="1.5" effort="30" velocity="2.0"/>
  </joint>
  <joint name="c_shoulder_pitch_joint" type="revolute">
    <parent link="c_yaw_link"/>
    <child link="c_upper_link"/>
    <origin xyz="0.3 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.0" upper="1.5" effort="30" velocity="2.0"/>
  </joint>
  <joint name="c_elbow_pitch_joint" type="revolute">
    <parent link="c_upper_link"/>
    <child link="c_fore_link"/>
    <origin xyz="0.3 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.0" upper="2.0" effort="20" velocity="2.0"/>
  </joint>
  <joint name="c_gripper_tool_joint" type="fixed">
    <parent link="c_fore_link"/>
    <child link="c_gripper_tool_frame"/>
    <origin xyz="0.15 0 0" rpy="0 0 0"/>
  </joint>
  <joint name="c_camera_optical_joint" type="fixed">
    <parent link="c_gripper_tool_frame"/>
    <child link="c_camera_optical_frame"/>
    <origin xyz="0 0 0" rpy="-1.5707963267948966 0 -1.5707963267948966"/>
  </joint>
</robot>
