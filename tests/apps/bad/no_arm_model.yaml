# Malformed scenario (ctest vpc_run_no_arm_model): no top-level model_file, and the second arm
# does not name its own
arms:
  - {name: west, model_file: ../../../models/ur5.urdf, base_link: base_link,
     camera_link: camera_optical_frame, q_init: [0, -pi/2, 0, -pi/2, 0, 0],
     q_star: [0, -pi/2, 0, -pi/2, 0, 0], target: {square: {side: 0.1, depth: 1.0}}}
  - {name: east, base_link: base_link, camera_link: camera_optical_frame,
     base_pose: {xyz: [0.8, 0, 0]}, q_init: [0, -pi/2, 0, -pi/2, 0, 0],
     q_star: [0, -pi/2, 0, -pi/2, 0, 0], target: {square: {side: 0.1, depth: 1.0}}}
