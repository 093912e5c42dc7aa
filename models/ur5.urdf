<?xml version="1.0"?>
<!--
  One UR5-class arm (6 DOF) with a short tool and an end-effector camera, for the vpc library.
  Written by this project from the UR5's published figures; it is not a copy of ur_description
  (docs/ur5.md tells how to load that public description instead).

  Kinematics: the UR5's published DH table, d1 = 0.089159, a2 = -0.425, a3 = -0.39225, d4 = 0.10915,
  d5 = 0.09465, d6 = 0.0823, laid out with the link frames and link names of the public ROS
  description (base_link, shoulder_link, upper_arm_link, forearm_link, wrist_1_link, wrist_2_link,
  wrist_3_link, ee_link, tool0): the shoulder offset 0.13585 and the elbow offset 0.1197 along the
  joint axes, and 0.093 to wrist 2, so that d4 = 0.13585 - 0.1197 + 0.093. Every pi/2 is written to
  double precision (the public file rounds it to 1.570796325): tool0 agrees with the DH table to
  1e-15 m, and with the public file to 2e-9 m, the effect of that rounding.
  - Frames: base_link z up, the base's cable outlet along -y (the public description's base_link,
    rotated by pi about z from the frame the robot's own controller calls "base"). At q = 0 the arm
    lies straight along base_link +x: tool0 at (0.81725, 0.19145, -0.00549), its z along +y.
  - Joint axes: pan about z; lift, elbow and wrist 1 parallel (base_link y at zero pan); wrist 2
    about its frame's z, wrist 3 about its frame's y. Positive rotations follow the right-hand rule.
  - Limits: +-2 pi on every joint; velocities 3.15 rad/s (pan, lift, elbow) and 3.2 rad/s (wrists);
    efforts 150 N m and 28 N m.
  - Inertia: the published masses 3.7, 8.393, 2.275, 1.219, 1.219, 0.1879 kg (base 4.0 kg), each
    with the inertia of a solid cylinder of the link's size about its centre (given beside it).

  Collision geometry: this project's own primitives (cylinders and boxes, 3 or 4 per link), fitted
  so that they ENCLOSE the robot's shape: every vertex, every edge midpoint and 20 random points per
  triangle of the public description's collision mesh of each link lie inside the union of that
  link's primitives (docs/ur5.md, "Collision primitives and the enclosure check"). Per link, the
  worst excess (the largest distance of a point outside; <= 0: none outside) and the volume of the
  union against the mesh's own volume:
    link             primitives  worst excess (m)  mesh volume (m^3)  union volume (m^3)  ratio
    base_link            3        -5.1e-05        3.475e-04          3.789e-04        1.09
    shoulder_link        3        -4.0e-05        1.548e-03          1.918e-03        1.24
    upper_arm_link       4        -1.4e-08        5.361e-03          6.610e-03        1.23
    forearm_link         4        -1.1e-07        2.491e-03          3.116e-03        1.25
    wrist_1_link         3        -5.3e-08        5.139e-04          6.376e-04        1.24
    wrist_2_link         3        -1.2e-08        5.137e-04          6.379e-04        1.24
    wrist_3_link         4        -1.3e-08        1.383e-04          1.479e-04        1.07
  The tool, the camera housing and the camera frame are this project's additions (marked below).
  camera_optical_frame, the tip of the chain vpc controls, is at the tool tip, 0.12 m out along
  tool0 z: xyz = (0, 0, 0.12), rpy = (0, 0, pi) in tool0 (in wrist_3_link: (0, 0.2023, 0),
  z_optical = +y, x_optical = -x, y_optical = +z). At q = 0 it is at (0.81725, 0.31145, -0.00549)
  in base_link, looking along +y with x_optical = +x and y_optical = -z.
-->
<robot name="ur5">
  <link name="base_link">
    <inertial>  <!-- 4.0 kg; solid cylinder r = 0.075, length 0.025 along z -->
      <mass value="4.0"/>
      <origin xyz="0 0 0.009" rpy="0 0 0"/>
      <inertia ixx="0.00583333" ixy="0" ixz="0" iyy="0.00583333" iyz="0" izz="0.01125"/>
    </inertial>
    <collision name="base_0">  <!-- the cable outlet (a small cylinder along y) -->
      <origin xyz="0 -0.09225 0.0055" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.0054" length="0.0357"/></geometry>
    </collision>
    <collision name="base_1">  <!-- the mounting disc -->
      <origin xyz="-0.0002 -0.0005 0.0057" rpy="0 0 0"/>
      <geometry><cylinder radius="0.0742" length="0.0176"/></geometry>
    </collision>
    <collision name="base_2">  <!-- the joint-1 bearing ring -->
      <origin xyz="-0.0004 0.0001 0.01775" rpy="0 0 0"/>
      <geometry><cylinder radius="0.0587" length="0.0067"/></geometry>
    </collision>
  </link>
  <!-- 1: shoulder pan about z, d1 = 0.089159 above the base. -->
  <joint name="shoulder_pan_joint" type="revolute">
    <parent link="base_link"/>
    <child link="shoulder_link"/>
    <origin xyz="0 0 0.089159" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="150" velocity="3.15"/>
  </joint>
  <link name="shoulder_link">
    <inertial>  <!-- 3.7 kg; solid cylinder r = 0.06, length 0.135 along z -->
      <mass value="3.7"/>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <inertia ixx="0.00894938" ixy="0" ixz="0" iyy="0.00894938" iyz="0" izz="0.00666"/>
    </inertial>
    <collision name="shoulder_0">  <!-- the pan motor housing, -y part -->
      <origin xyz="-0.00005 -0.0489 -0.00435" rpy="0 0 0"/>
      <geometry><box size="0.0917 0.0218 0.1219"/></geometry>
    </collision>
    <collision name="shoulder_1">  <!-- the pan motor housing -->
      <origin xyz="0.00005 0.0108 0.0016" rpy="0 0 0"/>
      <geometry><box size="0.1191 0.0978 0.1338"/></geometry>
    </collision>
    <collision name="shoulder_2">  <!-- the flange toward the upper arm -->
      <origin xyz="0 0.0651 -0.0001" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.0584" length="0.011"/></geometry>
    </collision>
  </link>
  <!-- 2: shoulder lift; shoulder offset 0.13585 along y; the upper arm frame's z runs along the arm. -->
  <joint name="shoulder_lift_joint" type="revolute">
    <parent link="shoulder_link"/>
    <child link="upper_arm_link"/>
    <origin xyz="0 0.13585 0" rpy="0 1.5707963267948966 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="150" velocity="3.15"/>
  </joint>
  <link name="upper_arm_link">
    <inertial>  <!-- 8.393 kg; solid cylinder r = 0.06, length 0.545 along z -->
      <mass value="8.393"/>
      <origin xyz="0 0 0.2125" rpy="0 0 0"/>
      <inertia ixx="0.215298" ixy="0" ixz="0" iyy="0.215298" iyz="0" izz="0.0151074"/>
    </inertial>
    <collision name="upper_arm_0">  <!-- the shoulder-lift housing -->
      <origin xyz="-0.0002 0.0017 0.00265" rpy="0 0 0"/>
      <geometry><box size="0.1194 0.1338 0.1249"/></geometry>
    </collision>
    <collision name="upper_arm_1">  <!-- the neck of the tube -->
      <origin xyz="0 0.0002 0.0764" rpy="0 0 0"/>
      <geometry><cylinder radius="0.0586" length="0.0228"/></geometry>
    </collision>
    <collision name="upper_arm_2">  <!-- the tube -->
      <origin xyz="0 0 0.21255" rpy="0 0 0"/>
      <geometry><cylinder radius="0.0507" length="0.2497"/></geometry>
    </collision>
    <collision name="upper_arm_3">  <!-- the elbow housing -->
      <origin xyz="-0.00005 0.0017 0.4111" rpy="0 0 0"/>
      <geometry><box size="0.1191 0.1338 0.1476"/></geometry>
    </collision>
  </link>
  <!-- 3: elbow; upper arm |a2| = 0.425, elbow offset 0.1197 back along y. -->
  <joint name="elbow_joint" type="revolute">
    <parent link="upper_arm_link"/>
    <child link="forearm_link"/>
    <origin xyz="0 -0.1197 0.425" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="150" velocity="3.15"/>
  </joint>
  <link name="forearm_link">
    <inertial>  <!-- 2.275 kg; solid cylinder r = 0.045, length 0.49 along z -->
      <mass value="2.275"/>
      <origin xyz="0 0 0.1865" rpy="0 0 0"/>
      <inertia ixx="0.0466707" ixy="0" ixz="0" iyy="0.0466707" iyz="0" izz="0.00230344"/>
    </inertial>
    <collision name="forearm_0">  <!-- the elbow housing -->
      <origin xyz="0.0001 0.0078 0.0016" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.0599" length="0.0936"/></geometry>
    </collision>
    <collision name="forearm_1">  <!-- the neck of the tube -->
      <origin xyz="0.0001 0.0074 0.05925" rpy="0 0 0"/>
      <geometry><box size="0.0846 0.0942 0.0307"/></geometry>
    </collision>
    <collision name="forearm_2">  <!-- the tube -->
      <origin xyz="0 0 0.21215" rpy="0 0 0"/>
      <geometry><cylinder radius="0.038" length="0.2753"/></geometry>
    </collision>
    <collision name="forearm_3">  <!-- the wrist-1 housing -->
      <origin xyz="-0.00005 -0.00485 0.3905" rpy="0 0 0"/>
      <geometry><box size="0.0779 0.1047 0.0816"/></geometry>
    </collision>
  </link>
  <!-- 4: wrist 1; forearm |a3| = 0.39225. -->
  <joint name="wrist_1_joint" type="revolute">
    <parent link="forearm_link"/>
    <child link="wrist_1_link"/>
    <origin xyz="0 0 0.39225" rpy="0 1.5707963267948966 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="28" velocity="3.2"/>
  </joint>
  <link name="wrist_1_link">
    <inertial>  <!-- 1.219 kg; solid cylinder r = 0.04, length 0.105 along z -->
      <mass value="1.219"/>
      <origin xyz="0 0.093 0" rpy="0 0 0"/>
      <inertia ixx="0.00160756" ixy="0" ixz="0" iyy="0.00160756" iyz="0" izz="0.0009752"/>
    </inertial>
    <collision name="wrist_1_0">  <!-- the wrist-1 flange -->
      <origin xyz="0 0.051 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.0379" length="0.0072"/></geometry>
    </collision>
    <collision name="wrist_1_1">  <!-- the wrist-2 motor housing -->
      <origin xyz="0.0001 0.0882 -0.00485" rpy="0 0 0"/>
      <geometry><box size="0.0776 0.0674 0.1047"/></geometry>
    </collision>
    <collision name="wrist_1_2">  <!-- its rounded end -->
      <origin xyz="0 0.1272 -0.0037" rpy="0 0 0"/>
      <geometry><box size="0.053 0.0108 0.1024"/></geometry>
    </collision>
  </link>
  <!-- 5: wrist 2 about z; 0.093 along y, so that d4 = 0.13585 - 0.1197 + 0.093 = 0.10915. -->
  <joint name="wrist_2_joint" type="revolute">
    <parent link="wrist_1_link"/>
    <child link="wrist_2_link"/>
    <origin xyz="0 0.093 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="28" velocity="3.2"/>
  </joint>
  <link name="wrist_2_link">
    <inertial>  <!-- 1.219 kg; solid cylinder r = 0.04, length 0.105 along y -->
      <mass value="1.219"/>
      <origin xyz="0 0 0.09465" rpy="0 0 0"/>
      <inertia ixx="0.00160756" ixy="0" ixz="0" iyy="0.0009752" iyz="0" izz="0.00160756"/>
    </inertial>
    <collision name="wrist_2_0">  <!-- the wrist-2 flange -->
      <origin xyz="-0.0004 -0.0038 0.05265" rpy="0 0 0"/>
      <geometry><cylinder radius="0.0415" length="0.0071"/></geometry>
    </collision>
    <collision name="wrist_2_1">  <!-- the wrist-3 motor housing -->
      <origin xyz="-0.0001 -0.00485 0.0886" rpy="0 0 0"/>
      <geometry><box size="0.0776 0.1047 0.065"/></geometry>
    </collision>
    <collision name="wrist_2_2">  <!-- its rounded end -->
      <origin xyz="0 -0.0041 0.1272" rpy="0 0 0"/>
      <geometry><box size="0.0566 0.1032 0.0124"/></geometry>
    </collision>
  </link>
  <!-- 6: wrist 3 about y; d5 = 0.09465. -->
  <joint name="wrist_3_joint" type="revolute">
    <parent link="wrist_2_link"/>
    <child link="wrist_3_link"/>
    <origin xyz="0 0 0.09465" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="28" velocity="3.2"/>
  </joint>
  <link name="wrist_3_link">
    <inertial>  <!-- 0.1879 kg; solid cylinder r = 0.0375, length 0.035 along y -->
      <mass value="0.1879"/>
      <origin xyz="0 0.0646 0" rpy="0 0 0"/>
      <inertia ixx="8.52401e-05" ixy="0" ixz="0" iyy="0.000132117" iyz="0" izz="8.52401e-05"/>
    </inertial>
    <collision name="wrist_3_0">  <!-- a small boss on the rim -->
      <origin xyz="0.0001 0.0623 0.04045" rpy="0 0 0"/>
      <geometry><cylinder radius="0.0038" length="0.0051"/></geometry>
    </collision>
    <collision name="wrist_3_1">  <!-- the wrist-3 flange ring -->
      <origin xyz="0.0001 0.05275 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.0378" length="0.0109"/></geometry>
    </collision>
    <collision name="wrist_3_2">  <!-- the wrist-3 body -->
      <origin xyz="0 0.06675 0.0003" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.038" length="0.0173"/></geometry>
    </collision>
    <collision name="wrist_3_3">  <!-- the tool flange -->
      <origin xyz="0 0.0786 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.0319" length="0.0066"/></geometry>
    </collision>
  </link>
  <!-- ee_link: the flange centre, d6 = 0.0823 out; x along the flange normal (the public description's end-effector frame). -->
  <joint name="ee_fixed_joint" type="fixed">
    <parent link="wrist_3_link"/>
    <child link="ee_link"/>
    <origin xyz="0 0.0823 0" rpy="0 0 1.5707963267948966"/>
  </joint>
  <link name="ee_link"/>
  <!-- tool0: the flange frame, z along the flange normal (the approach axis). -->
  <joint name="wrist_3_link-tool0_fixed_joint" type="fixed">
    <parent link="wrist_3_link"/>
    <child link="tool0"/>
    <origin xyz="0 0.0823 0" rpy="-1.5707963267948966 0 0"/>
  </joint>
  <link name="tool0"/>
  <!-- PROJECT ADDITION: a tool on the flange, a cylinder r = 0.04 from the flange to 0.12 out along tool0 z. -->
  <joint name="tool_joint" type="fixed">
    <parent link="tool0"/>
    <child link="tool_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="tool_link">
    <inertial>  <!-- 0.25 kg (estimate); solid cylinder r = 0.04, length 0.12 along z -->
      <mass value="0.25"/>
      <origin xyz="0 0 0.06" rpy="0 0 0"/>
      <inertia ixx="0.0004" ixy="0" ixz="0" iyy="0.0004" iyz="0" izz="0.0002"/>
    </inertial>
    <collision name="tool">
      <origin xyz="0 0 0.06" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04" length="0.12"/></geometry>
    </collision>
  </link>
  <!-- PROJECT ADDITION: the camera frame vpc controls, at the tool tip, ROS optical convention: z_optical = +z_tool0
       (the approach axis), x_optical = -x_tool0, y_optical = -y_tool0 (at q = 0: looking along base +y, x_optical = base +x,
       y_optical = base -z, i.e. image y down). -->
  <joint name="camera_optical_joint" type="fixed">
    <parent link="tool_link"/>
    <child link="camera_optical_frame"/>
    <origin xyz="0 0 0.12" rpy="0 0 3.141592653589793"/>
  </joint>
  <link name="camera_optical_frame"/>
  <!-- PROJECT ADDITION: the camera housing beside the tool, its front 0.025 beyond the flange, on the tool's image-top side
       (-y_optical), 2 mm clear of the tool. -->
  <joint name="camera_mount_joint" type="fixed">
    <parent link="wrist_3_link"/>
    <child link="camera_link"/>
    <origin xyz="0 0.0948 -0.0545" rpy="0 0 0"/>
  </joint>
  <link name="camera_link">
    <inertial>  <!-- 0.072 kg (estimate, a 90 x 25 x 25 mm depth camera); solid box -->
      <mass value="0.072"/>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <inertia ixx="7.5e-06" ixy="0" ixz="0" iyy="5.235e-05" iyz="0" izz="5.235e-05"/>
    </inertial>
    <collision name="camera_housing">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.09 0.025 0.025"/></geometry>
    </collision>
  </link>
</robot>
