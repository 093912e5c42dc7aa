# Harvesting a dense zone of a tree with two arms: eight fruit where both PR2 arms reach, four for
# each arm, taken one after the other, and a branch among them. harvest-one-arm.yaml picks the
# same fruit with the right arm alone; `bash scripts/main.sh` prints both (docs/results.md, "The harvest").
# Each fruit: the four corners of a 0.1 m square 1 m in front of where the camera picks it, seen
# centred in the image (s_star) at 1 m (z_star), as the paper's targets; an arm moves on to its
# next fruit once it has held the current one within the tolerance for the dwell time
# (docs/scenarios.md). F_b = torso_lift_link, metres.
name: "harvest two arms"
description: "Eight fruit in a shared zone, four per arm, with a branch among them."

model_file: ../../models/pr2_arms.urdf
joint_convention: pr2_paper

arms:
  - name: right
    base_link: torso_lift_link
    camera_link: r_camera_optical_frame
    targets:
      - {points: [[1.819, -0.048, -0.117], [1.819, -0.148, -0.117], [1.819, -0.148, -0.217], [1.819, -0.048, -0.217]],
         s_star: &centred [-0.05, -0.05, 0.05, -0.05, 0.05, 0.05, -0.05, 0.05], z_star: [1, 1, 1, 1]}
      - {points: [[1.759, -0.033, -0.112], [1.759, -0.133, -0.112], [1.759, -0.133, -0.212], [1.759, -0.033, -0.212]],
         s_star: *centred, z_star: [1, 1, 1, 1]}
      - {points: [[1.743, 0.002, -0.028], [1.743, -0.098, -0.028], [1.743, -0.098, -0.128], [1.743, 0.002, -0.128]],
         s_star: *centred, z_star: [1, 1, 1, 1]}
      - {points: [[1.825, -0.041, -0.071], [1.825, -0.141, -0.071], [1.825, -0.141, -0.171], [1.825, -0.041, -0.171]],
         s_star: *centred, z_star: [1, 1, 1, 1]}
  - name: left
    base_link: torso_lift_link
    camera_link: l_camera_optical_frame
    targets:
      - {points: [[1.764, 0.130, -0.107], [1.764, 0.030, -0.107], [1.764, 0.030, -0.207], [1.764, 0.130, -0.207]],
         s_star: *centred, z_star: [1, 1, 1, 1]}
      - {points: [[1.800, 0.103, -0.119], [1.800, 0.003, -0.119], [1.800, 0.003, -0.219], [1.800, 0.103, -0.219]],
         s_star: *centred, z_star: [1, 1, 1, 1]}
      - {points: [[1.789, 0.097, -0.072], [1.789, -0.003, -0.072], [1.789, -0.003, -0.172], [1.789, 0.097, -0.172]],
         s_star: *centred, z_star: [1, 1, 1, 1]}
      - {points: [[1.743, 0.076, -0.038], [1.743, -0.024, -0.038], [1.743, -0.024, -0.138], [1.743, 0.076, -0.138]],
         s_star: *centred, z_star: [1, 1, 1, 1]}

# Both arms straight forward (the paper's q_init).
q_init: [0, pi/2, 0, 0, 0, 0, 0,    0, pi/2, 0, 0, 0, 0, 0]

# A branch among the fruit: vertical, 0.11 m in front of the middle ones' picking poses (a
# capsule, its axis along its local z).
obstacles:
  - name: branch
    capsule: {center: [0.95, 0.0, -0.1], rpy: [0, 0, 0], radius: 0.02, length: 0.4}

# The library's defaults (the paper's section 5 figures, the fast strategy, a 20 ms deadline).
# The links are the paper's segments (Fig. 1), as the section 5 files: the capsules fitted to the
# PR2's shapes of the two arms (each arm's chain holds the torso) are closer than d_min at q_init,
# and the controller would find its first state infeasible (docs/scenarios.md, "Collision models").
controller: {collision_model: paper_segments}
# A fruit is held within 1e-3 (about 1 mm on the fruit at 1 m) for 0.5 s, then the next one is set.
simulation: {duration: 40, convergence_tolerance: 1e-3, dwell_s: 0.5, stop_when_converged: true}
