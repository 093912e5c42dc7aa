/// @file
/// @brief The projection every candidate plan goes through before it is re-checked (internal):
/// into the box of eq. (13), and its first input so that the next joint state is inside the
/// joint limits of eq. (14).
#pragma once

#include <algorithm>

#include <vpc/control/vpc_problem.hpp>
#include <vpc/core/types.hpp>

namespace vpc::detail {

/// @brief Moves x (the problem's variables) into the box of eq. (13), then moves each arm's first
/// input so that q0 + T_s u0 is inside the bounds the joint rows keep for every non-continuous
/// joint (VpcProblem::joint_row_lower(), joint_row_upper()), then into the box again (which
/// wins, so the applied velocity bound always holds); q0 is the measured state.
///
/// SLSQP meets the box (rows when preconditioned) and the joint-limit rows only to its tolerance,
/// and the applied command is the first input: this is a no-op for a point inside, and moves a
/// point the re-check would accept by at most the feasibility tolerance / T_s. Every constraint
/// is re-checked afterwards at the moved point.
inline void make_admissible(const VpcProblem& p, Eigen::Ref<VecX> x) {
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
