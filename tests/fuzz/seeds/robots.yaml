# Fuzzing seed: two arms of separate model files placed in F_b, camera axes, packages and
# clearances (paths from examples/scenarios, the fuzz target's folder).
packages: {models: ../../models}
arms:
  - name: west
    model_file: ../../models/ur5.urdf
    base_link: base_link
    camera_link: camera_optical_frame
    camera_axes: optical
    q_init: [0, -pi/2, 0, -pi/2, 0, 0]
    q_star: [0.1, -pi/2, 0, -pi/2, 0, 0]
    target: {square: {side: 0.1, depth: 1.0}}
  - name: east
    model_file: ../../models/ur5.urdf
    base_link: base_link
    camera_link: ee_link
    camera_axes: x_forward
    base_pose: {xyz: [0.8, 0, 0], rpy: [0, 0, pi]}
    q_init: [0, -pi/2, 0, -pi/2, 0, 0]
    q_star: [-0.1, -pi/2, 0, -pi/2, 0, 0]
    target: {square: {side: 0.1, depth: 1.0}}
obstacles:
  - name: table
    box: {center: [0.4, 0, -0.03], half_extents: [0.8, 0.5, 0.025]}
clearances:
  - {obstacle: table, d_min: 0.05}
  - {link: base_link, obstacle: "*", exclude: true}
  - {arm: west, link: wrist_3_link, with: {arm: east, link: wrist_3_link}, d_min: 0.15}
controller: {collision_model: capsules, self_collision: true, self_d_min: 0.02}
simulation: {duration: 1}
