/// @file
/// @brief The definitions of <vpc/solver/recheck.hpp>, which includes this file unless VPC_COMPILED
/// is defined (vpc/core/compiled.hpp).
#pragma once

#include <vpc/solver/recheck.hpp>

namespace vpc::detail {

VPC_INLINE Verdict judge(VpcProblem& p, const Eigen::Ref<const VecX>& x, double tol) {
  Verdict v;
  try {
    const Violation viol = p.max_violation(x, false);
    const double cost = p.evaluate(x, false).cost;
    v.feasible = viol.value <= tol;
    if (std::isfinite(viol.value) && std::isfinite(cost)) v.cost = cost;
  } catch (const std::exception&) {
  }
  return v;
}

VPC_INLINE Recheck recheck(VpcProblem& p, const Eigen::Ref<const VecX>& x) {
  Recheck c;
  try {
    c.violation = p.max_violation(x, false);
    if (!p.options().terminal || !p.terminal_active()) return c;
    const Evaluation& e = p.evaluate(x, false);
    for (Index r = 0; r < p.rows(); ++r) {
      if (p.row(r).kind == RowKind::Terminal) c.terminal = std::max(c.terminal, e.c(r));
    }
  } catch (const std::exception&) {
    c.violation = {std::numeric_limits<double>::infinity(), Violation::kNone};
    c.terminal = 0.0;
  }
  return c;
}

}  // namespace vpc::detail
