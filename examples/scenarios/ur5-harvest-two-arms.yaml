# Two UR5 arms on one cell picking fruit in a shared zone: two copies of models/ur5.urdf, west at
# the cell's origin and east 0.8 m along x, turned to face it, both bolted to one table. The fruit
# hang in a row 0.95 m out along +y, between the two bases; each arm picks three, one after the
# other, the cameras looking along +y. F_b is the cell's frame: west's base_link (z up), metres.
# Each fruit: a 0.1 m square 0.5 m in front of the camera at the configuration that picks it
# (its q_star), seen centred; an arm moves on to its next fruit once it has held the current one
# within the tolerance for the dwell time (docs/scenarios.md). The distance rows keep the capsules
# fitted to the URDF's collision shapes apart (the default collision model), and the ground truth
# measures the shapes themselves.
name: "ur5 harvest two arms"
description: "Two UR5 arms 0.8 m apart, six fruit in a shared zone, three per arm."

arms:
  - name: west
    model_file: ../../models/ur5.urdf
    base_link: base_link
    camera_link: camera_optical_frame
    q_init: [-0.0462, -1.8904, 1.6273, 0.2631, -0.0462, 1.4382]    # camera at (0.25, 0.3, 0.5)
    targets:                                                   # camera at ...
      - {q_star: [0.6398, -1.8597, 1.7367, 0.1229, 0.6398, 1.4786], square: &fruit {side: 0.1, depth: 0.5}}  # (0.15, 0.45, 0.45)
      - {q_star: [0.4654, -1.6641, 1.9688, -0.3047, 0.4654, 1.4786], square: *fruit}                         # (0.25, 0.45, 0.30)
      - {q_star: [0.5416, -1.6835, 1.1975, 0.4859, 0.5416, 1.4786], square: *fruit}                          # (0.20, 0.45, 0.60)
  - name: east
    model_file: ../../models/ur5.urdf
    base_link: base_link
    camera_link: camera_optical_frame
    base_pose: {xyz: [0.8, 0, 0], rpy: [0, 0, pi]}
    q_init: [3.1878, -1.2413, -2.1212, 0.2209, -0.0462, 1.4386]     # camera at (0.55, 0.3, 0.5)
    targets:
      - {q_star: [2.5018, -1.3453, -2.1833, 0.3870, 0.6398, 1.4791], square: *fruit}                        # (0.65, 0.45, 0.45)
      - {q_star: [2.6762, -1.7666, -2.2485, 0.8735, 0.4654, 1.4791], square: *fruit}                        # (0.55, 0.45, 0.30)
      - {q_star: [2.6000, -1.3498, -1.7879, -0.0039, 0.5416, 1.4791], square: *fruit}                         # (0.60, 0.45, 0.60)

# The table both arms stand on, its top 5 mm below the bases.
obstacles:
  - name: table
    box: {center: [0.4, 0, -0.03], half_extents: [0.8, 0.5, 0.025]}

# The last rule that matches a pair decides: 5 cm from the table for every link, but the links
# that touch it (or nearly) at every configuration are left out.
clearances:
  - {obstacle: table, d_min: 0.05}
  - {link: base_link, obstacle: table, exclude: true}
  - {link: shoulder_link, obstacle: table, exclude: true}
  - {link: upper_arm_link, obstacle: table, exclude: true}

simulation: {duration: 40, convergence_tolerance: 1e-3, dwell_s: 0.5, stop_when_converged: true}
