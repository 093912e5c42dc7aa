# Malformed scenario (ctest vpc_run_clearance_unknown_arm): a clearance naming an arm that is not
# in the scenario
model_file: ../../../models/pr2_arms.urdf
arms:
  - {name: right, base_link: torso_lift_link, camera_link: r_camera_optical_frame,
     target: {square: {side: 0.1, depth: 1.0}}}
q_init: [0, 0, 0, 0, 0, 0, 0]
q_star: [-0.2, 0, 0, 0, 0, 0, 0]
obstacles:
  - {name: post, sphere: {center: [0.8, 0, -0.3], radius: 0.05}}
clearances:
  - {arm: rihgt, obstacle: post, d_min: 0.05}
