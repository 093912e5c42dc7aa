<?xml version="1.0"?>
<!--
  Both 7-DOF PR2 arms, rooted at torso_lift_link, for the vpc library (Visual Predictive Control of two
  arms, Le Flecher et al., ICINCO 2019). Written by this project; it is not a copy of the PR2 description.

  Figures: the kinematic figures of the public PR2 description (pr2_description, BSD), as tabulated in
  docs/pr2_arms.md, and checked against it.
  - Origins and axes: every rpy on the chain is 0 0 0, so at q = 0 all frames are parallel to
    torso_lift_link and each arm is a straight horizontal line along +x.
  - Hard position limits: exact values of the description (pan r = -pi/4 +- 1.5, l = +pi/4 +- 1.5;
    upper-arm roll r = -1.55 +- 2.35, l = +1.55 +- 2.35). The safety_controller soft limits are given in
    the comments only; they are not encoded.
  - Velocities: upstream xacro scales each raw velocity by 0.6 (raw 3.48, 3.47, 5.45, 5.5, 6, 5.13, 6),
    giving 2.088, 2.082, 3.27, 3.3, 3.6, 3.078, 3.6 rad/s.
  - Efforts: 30 N m for joints 1-5, 10 N m for joints 6-7.
  - Inertia: the masses, centres of mass and inertia tensors of the description; its three roll links
    carry a placeholder 0.1 kg, kept, with the inertia of a solid ring of the link's size. The fingers
    (0.43 kg, on joints outside the chain) are not modelled.
  - Collision geometry: this project's own primitives (boxes and cylinders), written from the PR2's
    figures: each link's mesh extents in the public description (given beside each primitive), the
    gripper's finger joints over their whole opening, and a margin where the extents were not taken
    from the whole mesh (marked "estimated"). They err on the enclosing side. docs/pr2_arms.md
    ("Collision primitives") lists them with their sources. The roll links and the wrist links overlap
    their neighbours on the same body; no shape of one arm touches the other arm or the torso at q = 0.

  Frame torso_lift_link (the paper's F_b): x forward, y left, z up, origin midway between the two
  shoulder pan axes at shoulder height. The base and the torso lift joint are left out: in base_link,
  torso_lift_link is at (-0.05, 0, 0.739675 + torso_lift_joint). Its collision shapes are the torso
  between and above the shoulders (two boxes for the column, one for the top).

  Joint values are in the URDF convention. The paper's joint vector maps to it through
  q_urdf = s * q_paper + o (see include/vpc/kinematics/pr2_convention.hpp).

  The {r,l}_camera_optical_frame links are this project's addition: the PR2 has no end-effector
  camera. They sit at the gripper tool frame with the optical axis along the tool's +x.
-->
<robot name="pr2_arms">
  <link name="torso_lift_link">
    <inertial>
      <mass value="36.248046"/>
      <origin xyz="-0.1 0 -0.0885" rpy="0 0 0"/>
      <inertia ixx="2.771653750257" ixy="0.004284522609" ixz="-0.160418504506" iyy="2.510019507959" iyz="0.029664468704" izz="0.526432355569"/>
    </inertial>
    <collision>  <!-- torso column between the shoulders, back part (mesh: x from -0.2877, |y| <= 0.2080) -->
      <origin xyz="-0.2345 0 -0.17425" rpy="0 0 0"/>
      <geometry><box size="0.107 0.417 0.6645"/></geometry>
    </collision>
    <collision>  <!-- torso column, front wedge: a square turned by 45 deg, its front corner at x = -0.016
         (mesh: front edge x = -0.0165 at y = 0, corners (-0.1814, +-0.1649), z -0.5060 .. 0.1575) -->
      <origin xyz="-0.18146 0 -0.17425" rpy="0 0 0.7853981633974483"/>
      <geometry><box size="0.234 0.234 0.6645"/></geometry>
    </collision>
    <collision>  <!-- torso top above the shoulders (mesh: x -0.2877 .. 0.1116, |y| <= 0.2636, z 0.1575 .. 0.3140) -->
      <origin xyz="-0.088 0 0.23575" rpy="0 0 0"/>
      <geometry><box size="0.4 0.528 0.1575"/></geometry>
    </collision>
  </link>
  <!-- ================= Right arm (prefix r_) ================= -->
  <link name="r_shoulder_pan_link">
    <inertial>
      <mass value="25.799322"/>
      <origin xyz="-0.001201 0.024513 -0.098231" rpy="0 0 0"/>
      <inertia ixx="0.86617914248" ixy="-0.06086507933" ixz="-0.12118061183" iyy="0.87421714893" iyz="-0.05886609911" izz="0.27353821674"/>
    </inertial>
    <collision>  <!-- pan housing about the pan axis, z -0.4925 .. 0.1435 (mesh: r 0.1271, z -0.4910 .. 0.1419) -->
      <origin xyz="0 0 -0.1745" rpy="0 0 0"/>
      <geometry><cylinder radius="0.128" length="0.636"/></geometry>
    </collision>
    <collision>  <!-- its fork around the lift axis, |y| <= 0.128 (mesh: r 0.1275 about the lift axis, |y| <= 0.1270) -->
      <origin xyz="0.1 0 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.128" length="0.256"/></geometry>
    </collision>
    <collision>  <!-- where the fork joins the housing (mesh: r up to 0.141 about the pan axis there) -->
      <origin xyz="0.05 0 -0.145" rpy="0 0 0"/>
      <geometry><box size="0.06 0.256 0.07"/></geometry>
    </collision>
  </link>
  <!-- 1: pan about z; axis at (0, -0.188, 0). Limits = -pi/4 +- 1.5; soft -2.1353981634 / 0.564601836603. Velocity 0.6 x 3.48. -->
  <joint name="r_shoulder_pan_joint" type="revolute">
    <parent link="torso_lift_link"/>
    <child link="r_shoulder_pan_link"/>
    <origin xyz="0 -0.188 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.2853981634" upper="0.714601836603" effort="30" velocity="2.088"/>
  </joint>
  <link name="r_shoulder_lift_link">
    <inertial>
      <mass value="2.74988"/>
      <origin xyz="0.02195 -0.02664 -0.03127" rpy="0 0 0"/>
      <inertia ixx="0.02105584615" ixy="0.00496704022" ixz="-0.00194808955" iyy="0.02127223737" iyz="0.0011042549" izz="0.01975753814"/>
    </inertial>
    <collision>  <!-- lift housing about the lift axis, |y| <= 0.08 (mesh: r 0.1271, |y| <= 0.0751; estimated margin) -->
      <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.13" length="0.16"/></geometry>
    </collision>
  </link>
  <!-- 2: lift about y, 0.1 ahead of the pan axis; + tips the arm down. Soft -0.3536 / 1.2963. Velocity 0.6 x 3.47. -->
  <joint name="r_shoulder_lift_joint" type="revolute">
    <parent link="r_shoulder_pan_link"/>
    <child link="r_shoulder_lift_link"/>
    <origin xyz="0.1 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.5236" upper="1.3963" effort="30" velocity="2.082"/>
  </joint>
  <link name="r_upper_arm_roll_link">
    <inertial>  <!-- the public placeholder mass; inertia of a solid ring of this size -->
      <mass value="0.1"/>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <inertia ixx="0.00027" ixy="0" ixz="0" iyy="0.000139" iyz="0" izz="0.000139"/>
    </inertial>
    <collision>  <!-- roll ring, x 0.1185 .. 0.1405 (its collision mesh: r 0.0734, x 0.1189 .. 0.1404) -->
      <origin xyz="0.1295 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.0735" length="0.022"/></geometry>
    </collision>
  </link>
  <!-- 3: upper-arm roll about x (intersects axis 2). Limits = -1.55 +- 2.35; soft -3.75 / 0.65. Velocity 0.6 x 5.45. -->
  <joint name="r_upper_arm_roll_joint" type="revolute">
    <parent link="r_shoulder_lift_link"/>
    <child link="r_upper_arm_roll_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-3.9" upper="0.8" effort="30" velocity="3.27"/>
  </joint>
  <link name="r_upper_arm_link">
    <inertial>
      <mass value="6.01769"/>
      <origin xyz="0.21398 -0.01621 -0.0002" rpy="0 0 0"/>
      <inertia ixx="0.01537748957" ixy="0.00375711247" ixz="-0.00070852914" iyy="0.0747367044" iyz="-0.0001793645" izz="0.07608763307"/>
    </inertial>
    <collision>  <!-- upper arm body to the elbow fork (mesh: x 0.126 .. 0.483, |y| <= 0.0763, |z| <= 0.0869;
           estimated margin). Its shaft into the shoulder (x from -0.0523, within 0.0227 of the roll axis) stays inside
           the lift housing at every roll angle -->
      <origin xyz="0.3025 0 0" rpy="0 0 0"/>
      <geometry><box size="0.369 0.164 0.184"/></geometry>
    </collision>
  </link>
  <joint name="r_upper_arm_joint" type="fixed">
    <parent link="r_upper_arm_roll_link"/>
    <child link="r_upper_arm_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="r_elbow_flex_link">
    <inertial>
      <mass value="1.90327"/>
      <origin xyz="0.01014 0.00032 -0.01211" rpy="0 0 0"/>
      <inertia ixx="0.00346541989" ixy="0.00004066825" ixz="0.00043171614" iyy="0.00441606455" iyz="-0.00003968914" izz="0.00359156824"/>
    </inertial>
    <collision>  <!-- elbow clevis about the flex axis, |y| <= 0.04 (mesh: r 0.080; estimated) -->
      <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.085" length="0.08"/></geometry>
    </collision>
    <collision>  <!-- its neck to the forearm roll, x 0 .. 0.1 (mesh: r 0.046 at x 0.0926; estimated) -->
      <origin xyz="0.05 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.05" length="0.1"/></geometry>
    </collision>
  </link>
  <!-- 4: elbow flex about y, upper arm 0.4; - bends the forearm up. Soft -2.1213 / -0.15. Velocity 0.6 x 5.5. -->
  <joint name="r_elbow_flex_joint" type="revolute">
    <parent link="r_upper_arm_link"/>
    <child link="r_elbow_flex_link"/>
    <origin xyz="0.4 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.3213" upper="0.0" effort="30" velocity="3.3"/>
  </joint>
  <link name="r_forearm_roll_link">
    <inertial>  <!-- the public placeholder mass; inertia of a solid ring of this size -->
      <mass value="0.1"/>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <inertia ixx="8.82e-05" ixy="0" ixz="0" iyy="4.68e-05" iyz="0" izz="4.68e-05"/>
    </inertial>
    <collision>  <!-- roll ring (its collision mesh: r 0.0412, x 0.0919 .. 0.1065; its shaft, r 0.0106 from x = -0.0245,
           stays inside the elbow clevis at every roll angle) -->
      <origin xyz="0.099 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.042" length="0.018"/></geometry>
    </collision>
  </link>
  <!-- 5: forearm roll about x (intersects axis 4), continuous. Velocity 0.6 x 6. -->
  <joint name="r_forearm_roll_joint" type="continuous">
    <parent link="r_elbow_flex_link"/>
    <child link="r_forearm_roll_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit effort="30" velocity="3.6"/>
  </joint>
  <link name="r_forearm_link">
    <inertial>
      <mass value="2.57968"/>
      <origin xyz="0.18791 -0.00017 -0.00912" rpy="0 0 0"/>
      <inertia ixx="0.00364857222" ixy="0.00005215877" ixz="0.00071534842" iyy="0.01507736897" iyz="-0.0000131077" izz="0.01659310749"/>
    </inertial>
    <collision>  <!-- forearm, elbow half with the camera hump (mesh: x from 0.094, |y| <= 0.0601, z -0.0541 .. 0.0669) -->
      <origin xyz="0.1475 0 0.0065" rpy="0 0 0"/>
      <geometry><box size="0.115 0.13 0.131"/></geometry>
    </collision>
    <collision>  <!-- forearm, wrist half and the wrist fork (mesh: x to 0.3578, z -0.0487 .. 0.0363; estimated margin) -->
      <origin xyz="0.2825 0 -0.0065" rpy="0 0 0"/>
      <geometry><box size="0.165 0.13 0.095"/></geometry>
    </collision>
  </link>
  <joint name="r_forearm_joint" type="fixed">
    <parent link="r_forearm_roll_link"/>
    <child link="r_forearm_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="r_wrist_flex_link">
    <inertial>
      <mass value="0.61402"/>
      <origin xyz="-0.00157 0 -0.00075" rpy="0 0 0"/>
      <inertia ixx="0.00065165722" ixy="0.00000028864" ixz="0.00000303477" iyy="0.00019824443" iyz="-0.00000022645" izz="0.00064450498"/>
    </inertial>
    <collision>  <!-- wrist flex body (its convex hull: x -0.0370 .. 0.0280, |y| <= 0.0215, z -0.0404 .. 0.0370) -->
      <origin xyz="-0.0045 0 -0.00175" rpy="0 0 0"/>
      <geometry><box size="0.067 0.045 0.0795"/></geometry>
    </collision>
  </link>
  <!-- 6: wrist flex about y, forearm 0.321. Soft -2.0 / -0.1. Velocity 0.6 x 5.13. -->
  <joint name="r_wrist_flex_joint" type="revolute">
    <parent link="r_forearm_link"/>
    <child link="r_wrist_flex_link"/>
    <origin xyz="0.321 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.18" upper="0.0" effort="10" velocity="3.078"/>
  </joint>
  <link name="r_wrist_roll_link">
    <inertial>  <!-- the public placeholder mass; inertia of a solid ring of this size -->
      <mass value="0.1"/>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <inertia ixx="1.9e-05" ixy="0" ixz="0" iyy="1.24e-05" iyz="0" izz="1.24e-05"/>
    </inertial>
    <collision>  <!-- roll ring (its collision mesh: r 0.0190, x 0.0248 .. 0.0417) -->
      <origin xyz="0.03325 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.0195" length="0.0185"/></geometry>
    </collision>
  </link>
  <!-- 7: wrist roll about x (intersects axis 6), continuous. Velocity 0.6 x 6. -->
  <joint name="r_wrist_roll_joint" type="continuous">
    <parent link="r_wrist_flex_link"/>
    <child link="r_wrist_roll_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit effort="10" velocity="3.6"/>
  </joint>
  <link name="r_gripper_palm_link">
    <inertial>
      <mass value="0.58007"/>
      <origin xyz="0.06623 0.00053 -0.00119" rpy="0 0 0"/>
      <inertia ixx="0.00035223921" ixy="-0.00001580476" ixz="-0.0000009175" iyy="0.00067741312" iyz="-0.00000059554" izz="0.00086563316"/>
    </inertial>
    <collision>  <!-- palm (mesh: x 0.0294 .. 0.1256, |y| <= 0.051, |z| <= 0.0243; estimated margin) -->
      <origin xyz="0.0775 0 0" rpy="0 0 0"/>
      <geometry><box size="0.107 0.112 0.058"/></geometry>
    </collision>
    <collision>  <!-- both fingers and fingertips at any opening, 0 .. 0.548 rad (estimated: finger |z| <= 0.0278,
           reach x <= 0.21 closed and |y| <= 0.077 fully open) -->
      <origin xyz="0.1375 0 0" rpy="0 0 0"/>
      <geometry><box size="0.155 0.17 0.06"/></geometry>
    </collision>
  </link>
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
  <link name="l_shoulder_pan_link">
    <inertial>
      <mass value="25.799322"/>
      <origin xyz="-0.001201 0.024513 -0.098231" rpy="0 0 0"/>
      <inertia ixx="0.86617914248" ixy="-0.06086507933" ixz="-0.12118061183" iyy="0.87421714893" iyz="-0.05886609911" izz="0.27353821674"/>
    </inertial>
    <collision>  <!-- pan housing about the pan axis, z -0.4925 .. 0.1435 (mesh: r 0.1271, z -0.4910 .. 0.1419) -->
      <origin xyz="0 0 -0.1745" rpy="0 0 0"/>
      <geometry><cylinder radius="0.128" length="0.636"/></geometry>
    </collision>
    <collision>  <!-- its fork around the lift axis, |y| <= 0.128 (mesh: r 0.1275 about the lift axis, |y| <= 0.1270) -->
      <origin xyz="0.1 0 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.128" length="0.256"/></geometry>
    </collision>
    <collision>  <!-- where the fork joins the housing (mesh: r up to 0.141 about the pan axis there) -->
      <origin xyz="0.05 0 -0.145" rpy="0 0 0"/>
      <geometry><box size="0.06 0.256 0.07"/></geometry>
    </collision>
  </link>
  <!-- 1: pan about z; axis at (0, 0.188, 0). Limits = +pi/4 +- 1.5; soft -0.564601836603 / 2.1353981634. Velocity 0.6 x 3.48. -->
  <joint name="l_shoulder_pan_joint" type="revolute">
    <parent link="torso_lift_link"/>
    <child link="l_shoulder_pan_link"/>
    <origin xyz="0 0.188 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.714601836603" upper="2.2853981634" effort="30" velocity="2.088"/>
  </joint>
  <link name="l_shoulder_lift_link">
    <inertial>
      <mass value="2.74988"/>
      <origin xyz="0.02195 -0.02664 -0.03127" rpy="0 0 0"/>
      <inertia ixx="0.02105584615" ixy="0.00496704022" ixz="-0.00194808955" iyy="0.02127223737" iyz="0.0011042549" izz="0.01975753814"/>
    </inertial>
    <collision>  <!-- lift housing about the lift axis, |y| <= 0.08 (mesh: r 0.1271, |y| <= 0.0751; estimated margin) -->
      <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.13" length="0.16"/></geometry>
    </collision>
  </link>
  <!-- 2: lift about y, 0.1 ahead of the pan axis; + tips the arm down. Soft -0.3536 / 1.2963. Velocity 0.6 x 3.47. -->
  <joint name="l_shoulder_lift_joint" type="revolute">
    <parent link="l_shoulder_pan_link"/>
    <child link="l_shoulder_lift_link"/>
    <origin xyz="0.1 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.5236" upper="1.3963" effort="30" velocity="2.082"/>
  </joint>
  <link name="l_upper_arm_roll_link">
    <inertial>  <!-- the public placeholder mass; inertia of a solid ring of this size -->
      <mass value="0.1"/>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <inertia ixx="0.00027" ixy="0" ixz="0" iyy="0.000139" iyz="0" izz="0.000139"/>
    </inertial>
    <collision>  <!-- roll ring, x 0.1185 .. 0.1405 (its collision mesh: r 0.0734, x 0.1189 .. 0.1404) -->
      <origin xyz="0.1295 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.0735" length="0.022"/></geometry>
    </collision>
  </link>
  <!-- 3: upper-arm roll about x (intersects axis 2). Limits = +1.55 +- 2.35; soft -0.65 / 3.75. Velocity 0.6 x 5.45. -->
  <joint name="l_upper_arm_roll_joint" type="revolute">
    <parent link="l_shoulder_lift_link"/>
    <child link="l_upper_arm_roll_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.8" upper="3.9" effort="30" velocity="3.27"/>
  </joint>
  <link name="l_upper_arm_link">
    <inertial>
      <mass value="6.01769"/>
      <origin xyz="0.21405 0.01658 -0.00057" rpy="0 0 0"/>
      <inertia ixx="0.01530603856" ixy="-0.00339324862" ixz="0.00060765455" iyy="0.07473694455" iyz="-0.00019953729" izz="0.07601594191"/>
    </inertial>
    <collision>  <!-- upper arm body to the elbow fork (mesh: x 0.126 .. 0.483, |y| <= 0.0763, |z| <= 0.0869;
           estimated margin). Its shaft into the shoulder (x from -0.0523, within 0.0227 of the roll axis) stays inside
           the lift housing at every roll angle -->
      <origin xyz="0.3025 0 0" rpy="0 0 0"/>
      <geometry><box size="0.369 0.164 0.184"/></geometry>
    </collision>
  </link>
  <joint name="l_upper_arm_joint" type="fixed">
    <parent link="l_upper_arm_roll_link"/>
    <child link="l_upper_arm_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="l_elbow_flex_link">
    <inertial>
      <mass value="1.90327"/>
      <origin xyz="0.01014 0.00032 -0.01211" rpy="0 0 0"/>
      <inertia ixx="0.00346541989" ixy="0.00004066825" ixz="0.00043171614" iyy="0.00441606455" iyz="-0.00003968914" izz="0.00359156824"/>
    </inertial>
    <collision>  <!-- elbow clevis about the flex axis, |y| <= 0.04 (mesh: r 0.080; estimated) -->
      <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.085" length="0.08"/></geometry>
    </collision>
    <collision>  <!-- its neck to the forearm roll, x 0 .. 0.1 (mesh: r 0.046 at x 0.0926; estimated) -->
      <origin xyz="0.05 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.05" length="0.1"/></geometry>
    </collision>
  </link>
  <!-- 4: elbow flex about y, upper arm 0.4; - bends the forearm up. Soft -2.1213 / -0.15. Velocity 0.6 x 5.5. -->
  <joint name="l_elbow_flex_joint" type="revolute">
    <parent link="l_upper_arm_link"/>
    <child link="l_elbow_flex_link"/>
    <origin xyz="0.4 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.3213" upper="0.0" effort="30" velocity="3.3"/>
  </joint>
  <link name="l_forearm_roll_link">
    <inertial>  <!-- the public placeholder mass; inertia of a solid ring of this size -->
      <mass value="0.1"/>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <inertia ixx="8.82e-05" ixy="0" ixz="0" iyy="4.68e-05" iyz="0" izz="4.68e-05"/>
    </inertial>
    <collision>  <!-- roll ring (its collision mesh: r 0.0412, x 0.0919 .. 0.1065; its shaft, r 0.0106 from x = -0.0245,
           stays inside the elbow clevis at every roll angle) -->
      <origin xyz="0.099 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.042" length="0.018"/></geometry>
    </collision>
  </link>
  <!-- 5: forearm roll about x (intersects axis 4), continuous. Velocity 0.6 x 6. -->
  <joint name="l_forearm_roll_joint" type="continuous">
    <parent link="l_elbow_flex_link"/>
    <child link="l_forearm_roll_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit effort="30" velocity="3.6"/>
  </joint>
  <link name="l_forearm_link">
    <inertial>
      <mass value="2.57968"/>
      <origin xyz="0.18791 -0.00017 -0.00912" rpy="0 0 0"/>
      <inertia ixx="0.00364857222" ixy="0.00005215877" ixz="0.00071534842" iyy="0.01507736897" iyz="-0.0000131077" izz="0.01659310749"/>
    </inertial>
    <collision>  <!-- forearm, elbow half with the camera hump (mesh: x from 0.094, |y| <= 0.0601, z -0.0541 .. 0.0669) -->
      <origin xyz="0.1475 0 0.0065" rpy="0 0 0"/>
      <geometry><box size="0.115 0.13 0.131"/></geometry>
    </collision>
    <collision>  <!-- forearm, wrist half and the wrist fork (mesh: x to 0.3578, z -0.0487 .. 0.0363; estimated margin) -->
      <origin xyz="0.2825 0 -0.0065" rpy="0 0 0"/>
      <geometry><box size="0.165 0.13 0.095"/></geometry>
    </collision>
  </link>
  <joint name="l_forearm_joint" type="fixed">
    <parent link="l_forearm_roll_link"/>
    <child link="l_forearm_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="l_wrist_flex_link">
    <inertial>
      <mass value="0.61402"/>
      <origin xyz="-0.00157 0 -0.00075" rpy="0 0 0"/>
      <inertia ixx="0.00065165722" ixy="0.00000028864" ixz="0.00000303477" iyy="0.00019824443" iyz="-0.00000022645" izz="0.00064450498"/>
    </inertial>
    <collision>  <!-- wrist flex body (its convex hull: x -0.0370 .. 0.0280, |y| <= 0.0215, z -0.0404 .. 0.0370) -->
      <origin xyz="-0.0045 0 -0.00175" rpy="0 0 0"/>
      <geometry><box size="0.067 0.045 0.0795"/></geometry>
    </collision>
  </link>
  <!-- 6: wrist flex about y, forearm 0.321. Soft -2.0 / -0.1. Velocity 0.6 x 5.13. -->
  <joint name="l_wrist_flex_joint" type="revolute">
    <parent link="l_forearm_link"/>
    <child link="l_wrist_flex_link"/>
    <origin xyz="0.321 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.18" upper="0.0" effort="10" velocity="3.078"/>
  </joint>
  <link name="l_wrist_roll_link">
    <inertial>  <!-- the public placeholder mass; inertia of a solid ring of this size -->
      <mass value="0.1"/>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <inertia ixx="1.9e-05" ixy="0" ixz="0" iyy="1.24e-05" iyz="0" izz="1.24e-05"/>
    </inertial>
    <collision>  <!-- roll ring (its collision mesh: r 0.0190, x 0.0248 .. 0.0417) -->
      <origin xyz="0.03325 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.0195" length="0.0185"/></geometry>
    </collision>
  </link>
  <!-- 7: wrist roll about x (intersects axis 6), continuous. Velocity 0.6 x 6. -->
  <joint name="l_wrist_roll_joint" type="continuous">
    <parent link="l_wrist_flex_link"/>
    <child link="l_wrist_roll_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit effort="10" velocity="3.6"/>
  </joint>
  <link name="l_gripper_palm_link">
    <inertial>
      <mass value="0.58007"/>
      <origin xyz="0.06623 0.00053 -0.00119" rpy="0 0 0"/>
      <inertia ixx="0.00035223921" ixy="-0.00001580476" ixz="-0.0000009175" iyy="0.00067741312" iyz="-0.00000059554" izz="0.00086563316"/>
    </inertial>
    <collision>  <!-- palm (mesh: x 0.0294 .. 0.1256, |y| <= 0.051, |z| <= 0.0243; estimated margin) -->
      <origin xyz="0.0775 0 0" rpy="0 0 0"/>
      <geometry><box size="0.107 0.112 0.058"/></geometry>
    </collision>
    <collision>  <!-- both fingers and fingertips at any opening, 0 .. 0.548 rad (estimated: finger |z| <= 0.0278,
           reach x <= 0.21 closed and |y| <= 0.077 fully open) -->
      <origin xyz="0.1375 0 0" rpy="0 0 0"/>
      <geometry><box size="0.155 0.17 0.06"/></geometry>
    </collision>
  </link>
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
