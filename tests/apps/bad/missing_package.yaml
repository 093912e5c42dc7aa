# Malformed scenario (ctest vpc_run_missing_package): a package folder that does not exist
model_file: ../../../models/ur5.urdf
packages: {ur_description: no_such_folder}
arms:
  - {name: west, base_link: base_link, camera_link: camera_optical_frame,
     q_init: [0, -pi/2, 0, -pi/2, 0, 0], q_star: [0, -pi/2, 0, -pi/2, 0, 0],
     target: {square: {side: 0.1, depth: 1.0}}}
