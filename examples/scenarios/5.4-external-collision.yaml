# Paper section 5.4, "External collision scenario" (Figs. 12-13): the q* of section 5.2, with a
# point obstacle on the right arm's path (docs/pr2_arms.md: the right forearm passes 0.059 m from it on
# the straight joint path); the obstacle distance constraint keeps every right-arm link >= D_min.
# Format: docs/scenarios.md. Values: paper section 5 (Np = 5, T_s = 50 ms, |dq| <= 0.2 rad/s on the
# first step and 5 rad/s on the later ones, image bounds +-4, D_min = 0.1 m, local RK4 model with z*).
# Joint vectors are written as the paper prints them, [right arm (arm 1) | left arm (arm 2)],
# and mapped to the URDF by vpc::paper_to_urdf (docs/pr2_arms.md, "Proposed mapping").
name: "5.4 external collision"
description: "Paper section 5.4: the q* of section 5.2 with an obstacle on the right arm's path."

model_file: ../../models/pr2_arms.urdf
joint_convention: pr2_paper

# Arm 1 = right arm (r_), arm 2 = left arm (l_): docs/pr2_arms.md, "Which arm is arm 1".
# F_b = torso_lift_link; the cameras look along the tool frame's +x (docs/pr2_arms.md).
# The paper does not give its targets: each one is a 0.1 m square centred on the optical axis at
# z* = 1.0 m in front of the camera at q*, parallel to the image plane (docs/scenarios.md).
arms:
  - name: right
    base_link: torso_lift_link
    camera_link: r_camera_optical_frame
    target: {square: {side: 0.1, depth: 1.0}}
  - name: left
    base_link: torso_lift_link
    camera_link: l_camera_optical_frame
    target: {square: {side: 0.1, depth: 1.0}}

# q_init of section 5 (12 values printed, read as in docs/pr2_arms.md): both arms straight forward,
# the all-zero URDF configuration.
q_init: [0, pi/2, 0, 0, 0, 0, 0,    0, pi/2, 0, 0, 0, 0, 0]
# q* of section 5.4, the same as section 5.2.
q_star: [-pi/16, 3*pi/8, 0, pi/4, 0, pi/8, 0,    pi/16, pi/2, pi/4, pi/8, 0, 0, 0]

# The obstacle of sections 5.4/5.5, a point at O_Obs|F_b = (0.79, -0.27, -0.08) (a sphere of
# radius 0). It is 0.115 m from the right arm at q_init, on the right arm's path (docs/pr2_arms.md).
obstacles:
  - name: obstacle
    sphere: {center: [0.79, -0.27, -0.08], radius: 0}

# Controller: the library's defaults, which are the paper's section 5 figures (Np = 5, T_s = 50 ms,
# |dq| <= 0.2 rad/s on the first input and 5 rad/s on the later ones, image bounds +-4, D_min =
# 0.1 m, the local RK4 model; delta_tc = 0.5, which the paper does not give) with the library's
# fast, convergent strategy and a 20 ms deadline per step (docs/design.md). A scenario sets only
# what differs; `preset: paper_exact` gives the paper's literal problem (its cost alone, every row
# given to the solver).
# As in the paper's figures: the desired depth z* (the library's default is the measured depth)
# and every input free (the default frees 3); the links are the paper's segments between the
# joint origins (Fig. 1), which the distance rows keep D_min apart and the ground truth measures,
# not the PR2's collision shapes (docs/scenarios.md, "Collision models").
controller: {collision_model: paper_segments, depth: desired, control_horizon: 0}

# About 4 s at |dq| <= 0.2 rad/s (largest joint move pi/4 = 0.785 rad): 15 s leaves room.
simulation: {duration: 15, convergence_tolerance: 1e-4, stop_when_converged: true}
