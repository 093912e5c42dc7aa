# Malformed scenario (ctest vpc_run_base_links_unplaced): arms of two files with different base
# links and no base_pose: where one stands in the other's frame is unknown
model_file: ../../../models/pr2_arms.urdf
arms:
  - {name: ur5, model_file: ../../../models/ur5.urdf, base_link: base_link,
     camera_link: camera_optical_frame, q_init: [0, -pi/2, 0, -pi/2, 0, 0],
     q_star: [0, -pi/2, 0, -pi/2, 0, 0], target: {square: {side: 0.1, depth: 1.0}}}
  - {name: pr2, base_link: torso_lift_link, camera_link: r_camera_optical_frame,
     q_init: [0, 0, 0, 0, 0, 0, 0], q_star: [0.1, 0, 0, 0, 0, 0, 0],
     target: {square: {side: 0.1, depth: 1.0}}}
