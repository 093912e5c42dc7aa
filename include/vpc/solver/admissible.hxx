/// @file
/// @brief The definitions of <vpc/solver/admissible.hpp>, which includes this file unless
/// VPC_COMPILED is defined (vpc/core/compiled.hpp).
#pragma once

#include <vpc/solver/admissible.hpp>

namespace vpc::detail {

VPC_INLINE void make_admissible(const VpcProblem& p, Eigen::Ref<VecX> x) {
  const auto& lower = p.lower_bounds();
  const auto& upper = p.upper_bounds();
  for (Index i = 0; i < x.size(); ++i) {
    const std::size_t k = static_cast<std::size_t>(i);
    x(i) = std::min(std::max(x(i), lower[k]), upper[k]);
  }
  if (!p.options().joint_limits) return;
  const double dt = p.options().dt;
  for (Index a = 0; a < p.arms(); ++a) {
    const ArmModel<double>& model = p.task(a).model;
    const VecX& q0 = p.measured_joints(a);
    const Index off = p.x_offset(a);
    for (Index i = 0; i < model.dof(); ++i) {
      if (model.is_continuous(i)) continue;
      const std::size_t k = static_cast<std::size_t>(off + i);
      double& u = x(off + i);
      const double q1 = q0(i) + dt * u;
      const double hi = p.joint_row_upper(a, i), lo = p.joint_row_lower(a, i);
      if (q1 > hi) {
        u = (hi - q0(i)) / dt;
      } else if (q1 < lo) {
        u = (lo - q0(i)) / dt;
      }
      u = std::min(std::max(u, lower[k]), upper[k]);
    }
  }
}

}  // namespace vpc::detail
