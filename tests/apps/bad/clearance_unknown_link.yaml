# Malformed scenario (ctest vpc_run_clearance_unknown_link): a clearance naming a link the arm
# does not have, refused by the distance set while the scenario is read, before the run
model_file: ../../../models/pr2_arms.urdf
arms:
  - {name: right, base_link: torso_lift_link, camera_link: r_camera_optical_frame,
     target: {square: {side: 0.1, depth: 1.0}}}
q_init: [0, 0, 0, 0, 0, 0, 0]
q_star: [-0.2, 0, 0, 0, 0, 0, 0]
obstacles:
  - {name: post, sphere: {center: [0.8, 0, -0.3], radius: 0.05}}
clearances:
  - {arm: right, link: r_forarm_link, obstacle: post, d_min: 0.05}
