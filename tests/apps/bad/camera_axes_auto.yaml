# Malformed scenario (ctest vpc_run_camera_axes_auto): a camera link that is not an optical frame
# (the UR5's ee_link looks along its x axis) without camera_axes
model_file: ../../../models/ur5.urdf
arms:
  - {name: west, base_link: base_link, camera_link: ee_link,
     q_init: [0, -pi/2, 0, -pi/2, 0, 0], q_star: [0, -pi/2, 0, -pi/2, 0, 0],
     target: {square: {side: 0.1, depth: 1.0}}}
