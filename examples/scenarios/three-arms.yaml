# Three arms in one workspace: the two PR2 arms of section 5.2 and a third, smaller 3-DOF arm
# mounted above them (models/third_arm.urdf, written by the project), each with its camera and
# its own target, a 0.1 m square seen at 1 m from its camera's goal pose. Every pair of arms is
# kept d_min = 0.1 m apart (the paper's segments, as in section 5); vpc_run's ground truth also
# measures the clearance between the URDF's own shapes.
name: "three arms"
description: "The PR2 arms of section 5.2 and a third arm above them share the workspace."

arms:
  - name: right
    model_file: ../../models/pr2_arms.urdf
    base_link: torso_lift_link
    camera_link: r_camera_optical_frame
    q_init: [0, 0, 0, 0, 0, 0, 0]
    q_star: [-pi/16, pi/8, 0, -pi/4, 0, -pi/8, 0]      # section 5.2's q*, URDF convention
    target: {square: {side: 0.1, depth: 1.0}}
  - name: left
    model_file: ../../models/pr2_arms.urdf
    base_link: torso_lift_link
    camera_link: l_camera_optical_frame
    q_init: [0, 0, 0, 0, 0, 0, 0]
    q_star: [pi/16, 0, pi/4, -pi/8, 0, 0, 0]
    target: {square: {side: 0.1, depth: 1.0}}
  - name: third
    model_file: ../../models/third_arm.urdf
    base_link: torso_lift_link
    camera_link: c_camera_optical_frame
    q_init: [0, 0, 0]
    q_star: [0.2, 0.2, -0.3]
    target: {square: {side: 0.1, depth: 1.0}}

controller: {collision_model: paper_segments}
simulation: {duration: 20, convergence_tolerance: 1e-4, stop_when_converged: true}
