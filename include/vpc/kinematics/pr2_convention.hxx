/// @file
/// @brief The definitions of <vpc/kinematics/pr2_convention.hpp>, which includes this file unless
/// VPC_COMPILED is defined (vpc/core/compiled.hpp).
#pragma once

#include <vpc/kinematics/pr2_convention.hpp>

namespace vpc::detail {

VPC_INLINE void check_pr2_joint_vector(const char* where,
                                       const Eigen::Ref<const Eigen::VectorXd>& q) {
  if (q.size() == 0 || q.size() % kPr2ArmDof != 0) {
    raise(where, "joint vector: expected a multiple of 7 values (7 per PR2 arm), got " +
                     std::to_string(q.size()) + " (give 7 values for one arm, 14 for both)");
  }
  for (Index i = 0; i < q.size(); ++i) {
    if (!std::isfinite(q(i))) {
      std::ostringstream os;
      os << "joint vector: entry " << i << " (arm " << i / kPr2ArmDof + 1 << ", joint "
         << i % kPr2ArmDof + 1 << ") = " << q(i) << "; expected a finite angle in rad";
      raise(where, os.str());
    }
  }
}

}  // namespace vpc::detail

namespace vpc {

VPC_INLINE Eigen::VectorXd paper_to_urdf(const Eigen::Ref<const Eigen::VectorXd>& q_paper) {
  detail::check_pr2_joint_vector("paper_to_urdf", q_paper);
  const Eigen::Matrix<double, 7, 1> s = pr2_paper_sign();
  const Eigen::Matrix<double, 7, 1> o = pr2_paper_offset();
  Eigen::VectorXd q_urdf(q_paper.size());
  for (Index arm = 0; arm < q_paper.size() / kPr2ArmDof; ++arm) {
    q_urdf.segment<7>(arm * kPr2ArmDof) = s.cwiseProduct(q_paper.segment<7>(arm * kPr2ArmDof)) + o;
  }
  return q_urdf;
}

VPC_INLINE Eigen::VectorXd urdf_to_paper(const Eigen::Ref<const Eigen::VectorXd>& q_urdf) {
  detail::check_pr2_joint_vector("urdf_to_paper", q_urdf);
  const Eigen::Matrix<double, 7, 1> s = pr2_paper_sign();  // s ⊙ s = 1, so s is its own inverse.
  const Eigen::Matrix<double, 7, 1> o = pr2_paper_offset();
  Eigen::VectorXd q_paper(q_urdf.size());
  for (Index arm = 0; arm < q_urdf.size() / kPr2ArmDof; ++arm) {
    q_paper.segment<7>(arm * kPr2ArmDof) = s.cwiseProduct(q_urdf.segment<7>(arm * kPr2ArmDof) - o);
  }
  return q_paper;
}

VPC_INLINE Eigen::VectorXd pr2_paper_q_init() {
  constexpr double pi = detail::kPr2Pi;
  return detail::pr2_two_arms({0, pi / 2, 0, 0, 0, 0, 0,  //
                               0, pi / 2, 0, 0, 0, 0, 0});
}

VPC_INLINE Eigen::VectorXd pr2_paper_q_star_5_1() {
  constexpr double pi = detail::kPr2Pi;
  return detail::pr2_two_arms({-pi / 8, pi / 2, 0, 0, 0, 0, 0,  //
                               0, pi / 2, 0, 0, 0, 0, 0});
}

VPC_INLINE Eigen::VectorXd pr2_paper_q_star_5_2() {
  constexpr double pi = detail::kPr2Pi;
  return detail::pr2_two_arms({-pi / 16, 3 * pi / 8, 0, pi / 4, 0, pi / 8, 0,  //
                               pi / 16, pi / 2, pi / 4, pi / 8, 0, 0, 0});
}

VPC_INLINE Eigen::VectorXd pr2_paper_q_star_5_3() {
  constexpr double pi = detail::kPr2Pi;
  return detail::pr2_two_arms({pi / 16, 3 * pi / 8, 0, pi / 4, 0, pi / 8, 0,  //
                               -pi / 16, pi / 2, pi / 4, pi / 8, 0, 0, 0});
}

VPC_INLINE Eigen::VectorXd pr2_paper_q_init_5_5() {
  constexpr double pi = detail::kPr2Pi;
  return detail::pr2_two_arms({-pi / 8, 3 * pi / 8, 0, pi / 4, 0, pi / 8, 0,  //
                               pi / 16, pi / 2, pi / 4, pi / 8, 0, 0, 0});
}

VPC_INLINE Eigen::VectorXd pr2_paper_q_star_5_5() {
  constexpr double pi = detail::kPr2Pi;
  return detail::pr2_two_arms({pi / 20, pi / 2, -pi / 2, pi / 6, pi, pi / 4, 0,  //
                               -pi / 20, pi / 2, pi / 2, pi / 6, 0, 0, 0});
}

}  // namespace vpc
