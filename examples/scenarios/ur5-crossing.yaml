# Two UR5 arms crossing: two copies of models/ur5.urdf on one cell, west at the origin and east
# 0.8 m along x, turned to face it, both cameras looking along +y. Each arm goes over to the
# other's side: west from x = 0.2 to x = 0.5, low (z = 0.2 m) and far out (y = 0.7 m), east from
# x = 0.65 to x = 0.3, high (z = 0.65 m) and near (y = 0.3 m), so that east's forearm passes above
# and inside west's, their shapes about 0.13 m apart, the capsules within 2 cm of d_min = 0.1 m.
# F_b is the cell's frame: west's base_link (z up), metres. Each target: a 0.1 m square 0.5 m in
# front of the camera at q_star, seen centred.
name: "ur5 crossing"
description: "Two UR5 arms swap sides; the forearms pass each other."

arms:
  - name: west
    model_file: ../../models/ur5.urdf
    base_link: base_link
    camera_link: camera_optical_frame
    q_init: [0.9838, -1.1410, 1.6202, -0.4792, 0.9838, 1.4382]   # camera at (0.2, 0.7, 0.2)
    q_star: [0.6278, -0.7418, 0.9515, -0.2097, 0.6278, 1.4382]   # camera at (0.5, 0.7, 0.2)
    target: {square: {side: 0.1, depth: 0.5}}
  - name: east
    model_file: ../../models/ur5.urdf
    base_link: base_link
    camera_link: camera_optical_frame
    base_pose: {xyz: [0.8, 0, 0], rpy: [0, 0, pi]}
    q_init: [-3.0632, -0.9872, -1.8661, -0.2883, -0.0784, 1.4386]  # camera at (0.65, 0.3, 0.65)
    q_star: [-3.1186, -1.8309, -1.1687, -0.1419, -0.0230, 1.4386]  # camera at (0.3, 0.3, 0.65)
    target: {square: {side: 0.1, depth: 0.5}}

# The table both arms stand on, its top 5 mm below the bases; the pairs of the links that touch
# it at every configuration are left out (the last rule that matches a pair decides).
obstacles:
  - name: table
    box: {center: [0.4, 0, -0.03], half_extents: [0.8, 0.5, 0.025]}
clearances:
  - {obstacle: table, d_min: 0.05}
  - {link: base_link, obstacle: table, exclude: true}
  - {link: shoulder_link, obstacle: table, exclude: true}
  - {link: upper_arm_link, obstacle: table, exclude: true}

simulation: {duration: 30, convergence_tolerance: 1e-3, stop_when_converged: true}
