/// @file
/// @brief The definitions of <vpc/solver/cold_start.hpp>, which includes this file unless
/// VPC_COMPILED is defined (vpc/core/compiled.hpp).
#pragma once

#include <vpc/solver/cold_start.hpp>

namespace vpc::detail {

VPC_INLINE long resolved_rate_start(VpcProblem& p,
                                    const std::vector<std::unique_ptr<ResolvedRate>>& rates,
                                    const std::vector<VecX>& q,
                                    const std::vector<VecX>& s,
                                    const std::vector<VecX>& z,
                                    const std::vector<char>& cold,
                                    double tol,
                                    VecX& candidate,
                                    VecX& x) {
  const VpcOptions& o = p.options();
  const Index nc = p.blocking().control_horizon();
  const double span = static_cast<double>(o.horizon) * o.dt;
  candidate = x;
  long arms = 0;
  try {
    for (Index a = 0; a < p.arms(); ++a) {
      const std::size_t k = static_cast<std::size_t>(a);
      if (cold[k] == 0) continue;
      const ArmTask& t = p.task(a);
      const Index off = p.x_offset(a), dof = t.model.dof();
      const VecX& dq =
          rates[k]->command(q[k], s[k], z[k], t.s_star, 1.0 / span, o.velocity_bound_first);
      for (Index i = 0; i < dof; ++i) {
        double u = dq(i);
        if (o.joint_limits && !t.model.is_continuous(i)) {  // q0 + Np T_s u inside the limits
          u = std::min(std::max(u, (p.joint_row_lower(a, i) - q[k](i)) / span),
                       (p.joint_row_upper(a, i) - q[k](i)) / span);
        }
        for (Index b = 0; b < nc; ++b) candidate(off + b * dof + i) = u;
      }
      ++arms;
    }
  } catch (const std::exception&) {
    return 0;  // no resolved rate here: the cold arms start from zero
  }
  make_admissible(p, candidate);
  if (arms == 0 || !judge(p, candidate, tol).feasible) return 0;
  x = candidate;
  return arms;
}

}  // namespace vpc::detail
