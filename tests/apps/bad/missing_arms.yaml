# Malformed scenario (ctest vpc_run_missing_arms): no 'arms'
model_file: ../../../models/pr2_arms.urdf
q_init: [0, 0, 0, 0, 0, 0, 0]
q_star: [-0.2, 0, 0, 0, 0, 0, 0]
