# Two UR5 arms on one cell (ctest vpc_run_writes_self_collision): two copies of models/ur5.urdf,
# the second placed 0.8 m along x and turned to face the first. Each arm starts at its goal, so the
# run converges at once; vpc_run writes each arm's self-collision list, which a second run reads
# back (arms[0].srdf).
name: "two ur5"
arms:
  - name: west
    model_file: ../../models/ur5.urdf
    base_link: base_link
    camera_link: camera_optical_frame
    q_init: [0, -pi/2, 0, -pi/2, 0, 0]
    q_star: [0, -pi/2, 0, -pi/2, 0, 0]
    target: {square: {side: 0.1, depth: 1.0}}
  - name: east
    model_file: ../../models/ur5.urdf
    base_link: base_link
    camera_link: camera_optical_frame
    base_pose: {xyz: [0.8, 0, 0], rpy: [0, 0, pi]}
    q_init: [0, -pi/2, 0, -pi/2, 0, 0]
    q_star: [0, -pi/2, 0, -pi/2, 0, 0]
    target: {square: {side: 0.1, depth: 1.0}}
solver: {max_time_s: 1.0}
simulation: {duration: 1}
