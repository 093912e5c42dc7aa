<?xml version="1.0"?>
<!--
  Both 7-DOF PR2 arms, rooted at torso_lift_link, for the vpc library (Visual Predictive Control of two
  arms, paper in /work/shared/paper). Written by this project; it is not a copy of the PR2 description.

  Figures: the PR2 description's kinematic figures as tabulated in /work/shared/reference/PR2_ARMS.md
  (pr2_description/urdf/robot.xml of moveit_resources, BSD; see SOURCE.md there), and checked against it.
  - Origins and axes: every rpy on the chain is 0 0 0, so at q = 0 all frames are parallel to
    torso_lift_link and each arm is a straight horizontal line along +x.
  - Hard position limits: exact values of the description (pan r = -pi/4 +- 1.5, l = +pi/4 +- 1.5;
    upper-arm roll r = -1.55 +- 2.35, l = +1.55 +- 2.35). The safety_controller soft limits are given in
    the comments only; they are not encoded.
  - Velocities: upstream xacro scales each raw velocity by 0.6 (raw 3.48, 3.47, 5.45, 5.5, 6, 5.13, 6),
    giving 2.088, 2.082, 3.27, 3.3, 3.6, 3.078, 3.6 rad/s.
  - Efforts: 30 N m for joints 1-5, 10 N m for joints 6-7.
  No meshes, inertias or collision geometry: kinematics only.

  Frame torso_lift_link (the paper's F_b): x forward, y left, z up, origin midway between the two
  shoulder pan axes at shoulder height. The base and the torso lift joint are left out: in base_link,
  torso_lift_link is at (-0.05, 0, 0.739675 + torso_lift_joint).

  Joint values are in the URDF convention. The paper's joint vector maps to it through
  q_urdf = s * q_paper + o (see include/vpc/kinematics/pr2_convention.hpp).

  The {r,l}_camera_optical_frame links are this project's addition: the PR2 has no end-effector
  camera. They sit at the gripper tool frame with the optical axis along the tool's +x.
-->
<robot name="pr2_arms">
  <link name="torso_lift_link"/>
  <!-- ================= Right arm (prefix r_) ================= -->
  <link name="r_shoulder_pan_link"/>
  <!-- 1: pan about z; axis at (0, -0.188, 0). Limits = -pi/4 +- 1.5; soft -2.1353981634 / 0.564601836603. Velocity 0.6 x 3.48. -->
  <joint name="r_shoulder_pan_joint" type="revolute">
    <parent link="torso_lift_link"/>
    <child link="r_shoulder_pan_link"/>
    <origin xyz="0 -0.188 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.2853981634" upper="0.714601836603" effort="30" velocity="2.088"/>
  </joint>
  <link name="r_shoulder_lift_link"/>
  <!-- 2: lift about y, 0.1 ahead of the pan axis; + tips the arm down. Soft -0.3536 / 1.2963. Velocity 0.6 x 3.47. -->
  <joint name="r_shoulder_lift_joint" type="revolute">
    <parent link="r_shoulder_pan_link"/>
    <child link="r_shoulder_lift_link"/>
    <origin xyz="0.1 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.5236" upper="1.3963" effort="30" velocity="2.082"/>
  </joint>
  <link name="r_upper_arm_roll_link"/>
  <!-- 3: upper-arm roll about x (intersects axis 2). Limits = -1.55 +- 2.35; soft -3.75 / 0.65. Velocity 0.6 x 5.45. -->
  <joint name="r_upper_arm_roll_joint" type="revolute">
    <parent link="r_shoulder_lift_link"/>
    <child link="r_upper_arm_roll_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-3.9" upper="0.8" effort="30" velocity="3.27"/>
  </joint>
  <link name="r_upper_arm_link"/>
  <joint name="r_upper_arm_joint" type="fixed">
    <parent link="r_upper_arm_roll_link"/>
    <child link="r_upper_arm_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="r_elbow_flex_link"/>
  <!-- 4: elbow flex about y, upper arm 0.4; - bends the forearm up. Soft -2.1213 / -0.15. Velocity 0.6 x 5.5. -->
  <joint name="r_elbow_flex_joint" type="revolute">
    <parent link="r_upper_arm_link"/>
    <child link="r_elbow_flex_link"/>
    <origin xyz="0.4 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.3213" upper="0.0" effort="30" velocity="3.3"/>
  </joint>
  <link name="r_forearm_roll_link"/>
  <!-- 5: forearm roll about x (intersects axis 4), continuous. Velocity 0.6 x 6. -->
  <joint name="r_forearm_roll_joint" type="continuous">
    <parent link="r_elbow_flex_link"/>
    <child link="r_forearm_roll_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit effort="30" velocity="3.6"/>
  </joint>
  <link name="r_forearm_link"/>
  <joint name="r_forearm_joint" type="fixed">
    <parent link="r_forearm_roll_link"/>
    <child link="r_forearm_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="r_wrist_flex_link"/>
  <!-- 6: wrist flex about y, forearm 0.321. Soft -2.0 / -0.1. Velocity 0.6 x 5.13. -->
  <joint name="r_wrist_flex_joint" type="revolute">
    <parent link="r_forearm_link"/>
    <child link="r_wrist_flex_link"/>
    <origin xyz="0.321 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.18" upper="0.0" effort="10" velocity="3.078"/>
  </joint>
  <link name="r_wrist_roll_link"/>
  <!-- 7: wrist roll about x (intersects axis 6), continuous. Velocity 0.6 x 6. -->
  <joint name="r_wrist_roll_joint" type="continuous">
    <parent link="r_wrist_flex_link"/>
    <child link="r_wrist_roll_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit effort="10" velocity="3.6"/>
  </joint>
  <link name="r_gripper_palm_link"/>
  <joint name="r_gripper_palm_joint" type="fixed">
    <parent link="r_wrist_roll_link"/>
    <child link="r_gripper_palm_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="r_gripper_tool_frame"/>
  <!-- Tool frame 0.18 ahead of the wrist: at q = 0 it is 1.001 m ahead of the pan axis. -->
  <joint name="r_gripper_tool_joint" type="fixed">
    <parent link="r_gripper_palm_link"/>
    <child link="r_gripper_tool_frame"/>
    <origin xyz="0.18 0 0" rpy="0 0 0"/>
  </joint>
  <link name="r_camera_optical_frame"/>
  <!-- PROJECT ADDITION (not on the PR2): the paper's end-effector camera, ROS optical convention.
       z_optical = +x_tool (forward), x_optical = -y_tool (right), y_optical = -z_tool (down). -->
  <joint name="r_camera_optical_joint" type="fixed">
    <parent link="r_gripper_tool_frame"/>
    <child link="r_camera_optical_frame"/>
    <origin xyz="0 0 0" rpy="-1.5707963267948966 0 -1.5707963267948966"/>
  </joint>

  <!-- ================= Left arm (prefix l_) ================= -->
  <link name="l_shoulder_pan_link"/>
  <!-- 1: pan about z; axis at (0, 0.188, 0). Limits = +pi/4 +- 1.5; soft -0.564601836603 / 2.1353981634. Velocity 0.6 x 3.48. -->
  <joint name="l_shoulder_pan_joint" type="revolute">
    <parent link="torso_lift_link"/>
    <child link="l_shoulder_pan_link"/>
    <origin xyz="0 0.188 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.714601836603" upper="2.2853981634" effort="30" velocity="2.088"/>
  </joint>
  <link name="l_shoulder_lift_link"/>
  <!-- 2: lift about y, 0.1 ahead of the pan axis; + tips the arm down. Soft -0.3536 / 1.2963. Velocity 0.6 x 3.47. -->
  <joint name="l_shoulder_lift_joint" type="revolute">
    <parent link="l_shoulder_pan_link"/>
    <child link="l_shoulder_lift_link"/>
    <origin xyz="0.1 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.5236" upper="1.3963" effort="30" velocity="2.082"/>
  </joint>
  <link name="l_upper_arm_roll_link"/>
  <!-- 3: upper-arm roll about x (intersects axis 2). Limits = +1.55 +- 2.35; soft -0.65 / 3.75. Velocity 0.6 x 5.45. -->
  <joint name="l_upper_arm_roll_joint" type="revolute">
    <parent link="l_shoulder_lift_link"/>
    <child link="l_upper_arm_roll_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.8" upper="3.9" effort="30" velocity="3.27"/>
  </joint>
  <link name="l_upper_arm_link"/>
  <joint name="l_upper_arm_joint" type="fixed">
    <parent link="l_upper_arm_roll_link"/>
    <child link="l_upper_arm_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="l_elbow_flex_link"/>
  <!-- 4: elbow flex about y, upper arm 0.4; - bends the forearm up. Soft -2.1213 / -0.15. Velocity 0.6 x 5.5. -->
  <joint name="l_elbow_flex_joint" type="revolute">
    <parent link="l_upper_arm_link"/>
    <child link="l_elbow_flex_link"/>
    <origin xyz="0.4 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.3213" upper="0.0" effort="30" velocity="3.3"/>
  </joint>
  <link name="l_forearm_roll_link"/>
  <!-- 5: forearm roll about x (intersects axis 4), continuous. Velocity 0.6 x 6. -->
  <joint name="l_forearm_roll_joint" type="continuous">
    <parent link="l_elbow_flex_link"/>
    <child link="l_forearm_roll_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit effort="30" velocity="3.6"/>
  </joint>
  <link name="l_forearm_link"/>
  <joint name="l_forearm_joint" type="fixed">
    <parent link="l_forearm_roll_link"/>
    <child link="l_forearm_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="l_wrist_flex_link"/>
  <!-- 6: wrist flex about y, forearm 0.321. Soft -2.0 / -0.1. Velocity 0.6 x 5.13. -->
  <joint name="l_wrist_flex_joint" type="revolute">
    <parent link="l_forearm_link"/>
    <child link="l_wrist_flex_link"/>
    <origin xyz="0.321 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.18" upper="0.0" effort="10" velocity="3.078"/>
  </joint>
  <link name="l_wrist_roll_link"/>
  <!-- 7: wrist roll about x (intersects axis 6), continuous. Velocity 0.6 x 6. -->
  <joint name="l_wrist_roll_joint" type="continuous">
    <parent link="l_wrist_flex_link"/>
    <child link="l_wrist_roll_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit effort="10" velocity="3.6"/>
  </joint>
  <link name="l_gripper_palm_link"/>
  <joint name="l_gripper_palm_joint" type="fixed">
    <parent link="l_wrist_roll_link"/>
    <child link="l_gripper_palm_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="l_gripper_tool_frame"/>
  <!-- Tool frame 0.18 ahead of the wrist: at q = 0 it is 1.001 m ahead of the pan axis. -->
  <joint name="l_gripper_tool_joint" type="fixed">
    <parent link="l_gripper_palm_link"/>
    <child link="l_gripper_tool_frame"/>
    <origin xyz="0.18 0 0" rpy="0 0 0"/>
  </joint>
  <link name="l_camera_optical_frame"/>
  <!-- PROJECT ADDITION (not on the PR2): the paper's end-effector camera, ROS optical convention.
       z_optical = +x_tool (forward), x_optical = -y_tool (right), y_optical = -z_tool (down). -->
  <joint name="l_camera_optical_joint" type="fixed">
    <parent link="l_gripper_tool_frame"/>
    <child link="l_camera_optical_frame"/>
    <origin xyz="0 0 0" rpy="-1.5707963267948966 0 -1.5707963267948966"/>
  </joint>
</robot>
