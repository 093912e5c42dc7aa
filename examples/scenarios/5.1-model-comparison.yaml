# Paper section 5.1, "Comparison between the different prediction models" (Figs. 2-3): the arms
# are controlled from q_init to q* with the global model and the real depth (the ground truth);
# along the run, the optimal sequence of every step is also fed to the local Euler and local RK4
# models, with z and z*, and their predictions at the end of the horizon are compared
# (model_comparison: true; vpc_run writes model_errors.csv).
# Format: docs/scenarios.md. Values: paper section 5 (Np = 5, T_s = 50 ms, |dq| <= 0.2 rad/s on the
# first step and 5 rad/s on the later ones, image bounds +-4, D_min = 0.1 m).
# Joint vectors are written as the paper prints them, [right arm (arm 1) | left arm (arm 2)],
# and mapped to the URDF by vpc::paper_to_urdf (docs/pr2_arms.md, "Proposed mapping").
name: "5.1 model comparison"
description: "Paper section 5.1: global model with real depth; prediction errors of the six models."
model_comparison: true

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
# q* of section 5.1 (12 values printed, read as in docs/pr2_arms.md): only the right pan moves.
q_star: [-pi/8, pi/2, 0, 0, 0, 0, 0,    0, pi/2, 0, 0, 0, 0, 0]

obstacles: []

# Section 5.1 compares the prediction models on the paper's literal problem (its cost alone,
# every row given to the solver), controlled with the global model and the real depth. Its steps
# take 20-70 ms: a deadline of 1 s lets every solve end at the evaluation cap (60), so that the
# comparison is the same on any machine.
# The preset also models the links as the paper's segments (Fig. 1):
# controller.collision_model = paper_segments.
preset: paper_exact
controller: {model: global, depth: real}
solver: {max_time_s: 1.0}

# About 2 s at |dq| <= 0.2 rad/s (right pan moves pi/8 = 0.39 rad): 10 s leaves room.
simulation: {duration: 10, convergence_tolerance: 1e-4, stop_when_converged: true}
