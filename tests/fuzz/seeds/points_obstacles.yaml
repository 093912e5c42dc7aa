# Fuzzing seed: URDF convention, per-arm joint vectors, explicit points with and without q_star,
# every obstacle shape and every section.
name: points and obstacles
model_file: ../../models/pr2_arms.urdf
joint_convention: urdf
arms:
  - name: right
    base_link: torso_lift_link
    camera_link: r_camera_optical_frame
    q_init: [0, 0, 0, 0, 0, 0, 0]
    q_star: [-pi/8, 0, 0, 0, 0, 0, 0]
    target:
      points: [[2, -0.2, 0], [2, -0.1, 0], [2, -0.1, 0.1]]
  - name: left
    base_link: torso_lift_link
    camera_link: l_camera_optical_frame
    q_init: [0, 0, 0, 0, 0, 0, 0]
    target:
      points: [[2, 0.2, 0], [2, 0.3, 0]]
      s_star: [0, 0, 0.1, 0]
      z_star: [1, 1]
obstacles:
  - sphere: {center: [1, 0, 0], radius: 0.05}
  - box: {center: [1, 0, -0.5], rpy: [0, 0, pi/2], half_extents: [0.1, 0.2, 0.3]}
  - name: post
    cylinder: {center: [1.5, 0, 0], radius: 0.05, length: 1}
  - capsule: {center: [1.5, 0.5, 0], radius: 0.05, length: 0}
controller:
  model: global
  depth: real
  horizon: 3
  dt: 0.1
  velocity_bound_first: 0.3
  velocity_bound_later: 2
  image_min: [-3, -3]
  image_max: [3, 3]
  d_min: 0.05
  terminal_tolerance: 0.2
  link_radius: 0.02
  input_weight: 0.01
  constraints: {joint_limits: true, image_bounds: false, arm_distances: true,
                obstacle_distances: true, terminal: false}
solver:
  algorithm: mma
  max_time_s: 0.5
  max_evaluations: 30
  ftol_rel: 1e-5
  ftol_abs: 1e-12
  xtol_rel: 1e-4
  xtol_abs: 1e-8
  constraint_tolerance: 1e-7
  feasibility_tolerance: 1e-5
  warm_start: false
  precondition: true
  precondition_regularization: 1e-3
simulation:
  duration: 2
  convergence_tolerance: 1e-3
  stop_when_converged: false
  feature_noise_std: 0.001
  seed: 42
model_comparison: true
