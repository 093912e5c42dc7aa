# Fuzzing seed: another model, a 2-joint planar arm and a third PR2-like arm.
model_file: ../../models/planar_2dof.urdf
arms:
  - name: planar
    base_link: base
    camera_link: camera_optical_frame
    q_init: [0, 0]
    q_star: [0.1, -0.1]
    target: {square: {side: 0.2, depth: 2}}
controller: {horizon: 2, control_horizon: 0, dt: 0.05}
