<?xml version="1.0"?>
<!-- Malformed model for tests/apps/bad/broken_urdf.yaml: the robot element is never closed. -->
<robot name="broken">
  <link name="torso_lift_link"/>
  <joint name="j" type="revolute">
    <parent link="torso_lift_link"/>
