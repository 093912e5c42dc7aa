# Malformed scenario (ctest vpc_run_no_joint_chain): an arm whose chain has no moving joint
model_file: ../../../models/pr2_arms.urdf
arms:
  - {name: right, base_link: torso_lift_link, camera_link: torso_lift_link,
     target: {square: {side: 0.1, depth: 1.0}}}
q_init: [0, 0, 0, 0, 0, 0, 0]
q_star: [-0.2, 0, 0, 0, 0, 0, 0]
