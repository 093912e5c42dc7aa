# Paper section 5.3, "Auto-collision scenario" (Figs. 7-11): both pans turn inward and the arms
# must cross to reach their targets (PR2_ARMS.md: 0.034 m on the straight joint path, 0.074 m at
# q*); the inter-arm distance constraint keeps every pair of links >= D_min. No obstacle.
# Format: docs/scenarios.md. Values: paper section 5 (Np = 5, T_s = 50 ms, |dq| <= 0.2 rad/s on the
# first step and 5 rad/s on the later ones, image bounds +-4, D_min = 0.1 m, local RK4 model with z*).
# Joint vectors are written as the paper prints them, [right arm (arm 1) | left arm (arm 2)],
# and mapped to the URDF by vpc::paper_to_urdf (PR2_ARMS.md, "Proposed mapping").
name: "5.3 auto-collision"
description: "Paper section 5.3: the arms cross; the inter-arm distance stays above D_min."

model_file: ../../models/pr2_arms.urdf
joint_convention: pr2_paper

# Arm 1 = right arm (r_), arm 2 = left arm (l_): PR2_ARMS.md, "Which arm is arm 1".
# F_b = torso_lift_link; the cameras look along the tool frame's +x (PR2_ARMS.md).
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

# q_init of section 5 (12 values printed, read as in PR2_ARMS.md): both arms straight forward,
# the all-zero URDF configuration.
q_init: [0, pi/2, 0, 0, 0, 0, 0,    0, pi/2, 0, 0, 0, 0, 0]
# q* of section 5.3.
q_star: [pi/16, 3*pi/8, 0, pi/4, 0, pi/8, 0,    -pi/16, pi/2, pi/4, pi/8, 0, 0, 0]

obstacles: []

controller:
  model: local_rk4          # sections 5.2-5.5: local model integrated by Runge-Kutta ...
  depth: desired            # ... with the desired depth z*
  horizon: 5                # Np
  dt: 0.05                  # T_s = 50 ms
  velocity_bound_first: 0.2 # kappa = [-0.2 0.2] on the first prediction step
  velocity_bound_later: 5   # kappa = [-5 5] on the later ones
  image_min: [-4, -4]       # S_min
  image_max: [4, 4]         # S_max
  d_min: 0.1                # D_min, metres
  terminal_tolerance: 0.5   # delta_tc (not given by the paper)
  # lambda of lambda |x|^2 added to eq. (11): not in the paper. Eq. (11) is flat along whole
  # directions (the arms' redundancy, the later inputs), so its minimiser is not unique and a solve
  # truncated at the evaluation cap wanders there; 1e-7 makes it unique and small enough that the loops still converge to
  # 1e-4 (docs/benchmarks.md, "Levers"). 0 gives the paper's cost.
  input_weight: 1e-7
  # rho of rho sum_j |u_j - u_{j-1}|^2 added to eq. (11): not in the paper either. It ties the
  # later inputs (bounded only by 5 rad/s) to the first, so a solve converges in a few iterations
  # instead of wandering to the cap, and it vanishes on a constant plan, so the goal is unchanged
  # (docs/benchmarks.md, "Levers").
  input_rate_weight: 1e-4
  constraints: {joint_limits: true, image_bounds: true, arm_distances: true,
                obstacle_distances: true, terminal: true}

# an evaluation cap, not wall time, bounds each solve, so that a run gives the same result on any machine; the step times are measured and reported
# screening: SLSQP gets the rows near active and one guard row (an upper bound) for the others.
# With screening, the arms are solved one by one while no arm-arm row is near active
# (solver.separate_arms, on by default; docs/scenarios.md).
solver: {algorithm: slsqp, max_time_s: 1.0, max_evaluations: 60, screening: true}

# About 4 s at |dq| <= 0.2 rad/s (largest joint move pi/4 = 0.785 rad): 15 s leaves room.
simulation: {duration: 15, convergence_tolerance: 1e-4, stop_when_converged: true}
