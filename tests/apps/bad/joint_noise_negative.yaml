# Malformed scenario (ctest vpc_run_joint_noise_negative): joint_noise_std < 0
model_file: ../../../models/pr2_arms.urdf
arms:
  - {name: right, base_link: torso_lift_link, camera_link: r_camera_optical_frame,
     target: {square: {side: 0.1, depth: 1.0}}}
q_init: [0, 0, 0, 0, 0, 0, 0]
q_star: [-0.2, 0, 0, 0, 0, 0, 0]
controller: {joint_noise_std: -1e-4}
