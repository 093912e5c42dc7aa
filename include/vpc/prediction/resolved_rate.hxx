/// @file
/// @brief The definitions of <vpc/prediction/resolved_rate.hpp>, which includes this file unless
/// VPC_COMPILED is defined (vpc/core/compiled.hpp).
#pragma once

#include <vpc/prediction/resolved_rate.hpp>

namespace vpc {

VPC_INLINE const VecX& ResolvedRate::command(const Eigen::Ref<const VecX>& q,
                                             const Eigen::Ref<const VecX>& s,
                                             const Eigen::Ref<const VecX>& z,
                                             const Eigen::Ref<const VecX>& s_star,
                                             double gain,
                                             double bound) {
  VPC_CHECK_SIZE("ResolvedRate::command", "s_star (desired features)", 2 * points_, s_star.size());
  linearize(q, s, z);
  e_ = s - s_star;
  return rate(e_, gain, bound);
}

VPC_INLINE const MatX& ResolvedRate::linearize(const Eigen::Ref<const VecX>& q,
                                               const Eigen::Ref<const VecX>& s,
                                               const Eigen::Ref<const VecX>& z) {
  constexpr const char* kWhere = "ResolvedRate::linearize";
  VPC_CHECK_SIZE(kWhere, "q (joints)", model_.dof(), q.size());
  VPC_CHECK_FINITE(q, kWhere, "q (joints)", "finite joint values");
  stacked_interaction_matrix<double>(s, z, L_);  // checks s, z
  forward_kinematics(model_, q, data_);
  camera_jacobian(model_, data_, J_);
  A_.noalias() = L_ * J_;
  svd_.compute(A_);
  return A_;
}

VPC_INLINE const VecX& ResolvedRate::rate(const Eigen::Ref<const VecX>& e,
                                          double gain,
                                          double bound) {
  VPC_CHECK_SIZE("ResolvedRate::rate", "e (feature error)", 2 * points_, e.size());
  VPC_CHECK(std::isfinite(gain) && gain > 0 && std::isfinite(bound) && bound > 0,
            "ResolvedRate::rate",
            "gain = " + detail::to_text(gain) + ", bound = " + detail::to_text(bound) +
                "; expected finite values > 0");
  // (L J)^+ e over the singular values above a relative threshold (the redundant directions
  // of a 7-joint arm and a 6-dof camera have none).
  svd_.solve(e, kRelativeRankThreshold, dq_);
  dq_ *= -gain;
  const double top = dq_.cwiseAbs().maxCoeff();
  if (!std::isfinite(top)) {
    dq_.setZero();  // a degenerate L J: no direction to follow
  } else if (top > bound) {
    dq_ *= bound / top;
  }
  return dq_;
}

}  // namespace vpc
