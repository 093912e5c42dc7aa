// Shared set-up of the tests and benchmarks: the PR2 arms of models/pr2_arms.urdf, the paper's
// configurations in the model's convention, and square targets at z* = 1 m in front of a camera.
#pragma once

#include <string>
#include <vector>

#include <vpc/vpc.hpp>

namespace vpc::test {

inline const std::string& models_dir() {
  static const std::string dir = VPC_MODELS_DIR;
  return dir;
}

inline ArmModel<double> pr2_arm(const std::string& side) {
  return ArmModel<double>::from_urdf_file(models_dir() + "/pr2_arms.urdf", "torso_lift_link",
                                          side + "_camera_optical_frame");
}

/// Target of `model` seen at the goal configuration q_star (square of 0.1 m at 1 m).
inline SquareTarget target_at(const ArmModel<double>& model,
                              const VecX& q_star,
                              double depth = 1.0,
                              double side = 0.1) {
  ArmData<double> data(model);
  forward_kinematics(model, q_star, data);
  return square_target(data.base_T_tip, depth, side);
}

/// URDF joint vector of one PR2 arm (arm 0 = right, 1 = left) of a 14-vector in paper convention.
inline VecX pr2_urdf(const VecX& paper14, int arm) {
  return paper_to_urdf(paper14).segment(7 * arm, 7);
}

}  // namespace vpc::test
