#set controller.horizon=7
#set arms[0].target.square.depth=0.8
#set arms.1.name=port
#set q_init=[0, pi/2, 0, 0, 0, 0, 0,  0, pi/2, 0, 0, 0, 0, 0]
# Fuzzing seed: the leading '#set' lines are passed as --set overrides by fuzz_scenario.
model_file: ../../models/pr2_arms.urdf
joint_convention: pr2_paper
arms:
  - {name: right, base_link: torso_lift_link, camera_link: r_camera_optical_frame,
     target: {square: {side: 0.1, depth: 1.0}}}
  - {name: left, base_link: torso_lift_link, camera_link: l_camera_optical_frame,
     target: {square: {side: 0.1, depth: 1.0}}}
q_star: [-pi/16, 3*pi/8, 0, pi/4, 0, pi/8, 0,  pi/16, pi/2, pi/4, pi/8, 0, 0, 0]
simulation: {duration: 2}
