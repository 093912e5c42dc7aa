# Malformed scenario (ctest vpc_run_srdf_unknown_link): an SRDF (ur5_typo.srdf) naming a link the
# URDF does not have
model_file: ../../../models/ur5.urdf
arms:
  - {name: west, base_link: base_link, camera_link: camera_optical_frame, srdf: ur5_typo.srdf,
     q_init: [0, -pi/2, 0, -pi/2, 0, 0], q_star: [0, -pi/2, 0, -pi/2, 0, 0],
     target: {square: {side: 0.1, depth: 1.0}}}
