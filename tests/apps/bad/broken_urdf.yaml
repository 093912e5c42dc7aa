# Malformed scenario (ctest vpc_run_broken_urdf): a model file that is not valid XML (broken.urdf)
model_file: broken.urdf
arms:
  - {name: right, base_link: torso_lift_link, camera_link: r_camera_optical_frame,
     target: {square: {side: 0.1, depth: 1.0}}}
q_init: [0, 0, 0, 0, 0, 0, 0]
q_star: [-0.2, 0, 0, 0, 0, 0, 0]
